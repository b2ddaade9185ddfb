<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="TrackingController" instantiationToken="{a2a032c4-2d1e-078d-8965-c4d87f980022}" description="Trajectory-tracking backstepping controller with an autopilot in the loop (Sun, Beard and Pack): integrates its design model, pulled toward the measured position, and commands its airspeed, course and altitude" generationTool="uav-track-fmu 0.1.0" version="0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="TrackingController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="s2">
      <BaseUnit s="2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusError" description="Errors (always reported)"/>
    <Category name="logStatusFatal" description="Fatal errors (always reported)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="300.0" stepSize="0.2"/>
  <ModelVariables>
    <Float64 name="time" valueReference="107" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="position.north" valueReference="0" description="Measured UAV position eta, north" causality="input" variability="continuous" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="position.east" valueReference="1" description="Measured UAV position eta, east" causality="input" variability="continuous" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="position.down" valueReference="2" description="Measured UAV position eta, down" causality="input" variability="continuous" unit="m" min="-10000000.0" max="10000000.0" start="-100.0"/>
    <Float64 name="velocity.north" valueReference="3" description="Measured ground velocity eta&apos;, north (for delta&apos; = ell (eta&apos; - eta_hat&apos;))" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="15.0"/>
    <Float64 name="velocity.east" valueReference="4" description="Measured ground velocity eta&apos;, east" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="velocity.down" valueReference="5" description="Measured ground velocity eta&apos;, down" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="wind.north" valueReference="6" description="Wind estimate w_c, north" causality="input" variability="continuous" unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    <Float64 name="wind.east" valueReference="7" description="Wind estimate w_c, east" causality="input" variability="continuous" unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    <Float64 name="wind.down" valueReference="8" description="Wind estimate w_c, down; accepted but not used: the design model flies in the horizontal wind, the autopilot holds altitude against vertical air motion" causality="input" variability="continuous" unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    <Float64 name="command.airspeed" valueReference="9" description="Airspeed command: design-model airspeed V_hat_a" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="command.course" valueReference="10" description="Course command chi_hat = atan2(V_hat sin psi_hat cos gamma_hat + w_e, V_hat cos psi_hat cos gamma_hat + w_n)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="command.altitude" valueReference="11" description="Altitude command: design-model altitude -p_hat_d" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="reference.north" valueReference="12" description="Reference eta_d(t) of eq. (16), north" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="reference.east" valueReference="13" description="Reference eta_d(t), east" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="reference.down" valueReference="14" description="Reference eta_d(t), down" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="model.north" valueReference="15" description="Design-model position eta_hat, north" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="model.east" valueReference="16" description="Design-model position eta_hat, east" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="model.down" valueReference="17" description="Design-model position eta_hat, down" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="model.airspeed" valueReference="18" description="Design-model airspeed V_hat_a" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="model.flightPathAngle" valueReference="19" description="Design-model flight-path angle gamma_hat_a" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="model.heading" valueReference="20" description="Design-model heading psi_hat" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="model.roll" valueReference="21" description="Design-model roll phi_hat" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="model.velocity.north" valueReference="22" description="Design-model ground velocity eta_hat&apos; = f1 + w_c + delta (the commands fly f1 + w_c), north" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="model.velocity.east" valueReference="23" description="Design-model ground velocity, east" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="model.velocity.down" valueReference="24" description="Design-model ground velocity, down" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="model.thrust" valueReference="25" description="Design-model input u_tau (eq. 6)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="model.loadFactor" valueReference="26" description="Design-model input u_n (eq. 6)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="model.rollRate" valueReference="27" description="Design-model input u_phi (eq. 7)" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="error.tracking" valueReference="28" description="Tracking error |eta - eta_d|" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="error.model" valueReference="29" description="Design-model error |eta_hat - eta_d| (Lemma 1)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="error.observer" valueReference="30" description="Observer error |eta - eta_hat| (Theorem 1, bound N/ell)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="lyapunov" valueReference="31" description="V3 of Lemma 1 (eq. 11) on the design model" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Boolean name="saturated" valueReference="32" description="A flight-envelope limit of the design model is active" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="k1" valueReference="33" description="Backstepping gain k1 &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.0" max="1000.0" start="0.2"/>
    <Float64 name="k2" valueReference="34" description="Backstepping gain k2 &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.0" max="1000.0" start="1.0"/>
    <Float64 name="k3" valueReference="35" description="Backstepping gain k3 &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.0" max="1000.0" start="10.0"/>
    <Float64 name="ell" valueReference="36" description="Pull of the design model toward the measured position, delta = ell (eta - eta_hat); 0 = Lemma 1 alone" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.0" max="1000.0" start="0.1"/>
    <Float64 name="trajectory.radius" valueReference="37" description="Orbit radius R" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" max="1000000.0" start="200.0"/>
    <Float64 name="trajectory.groundSpeed" valueReference="38" description="Ground speed V_g; omega0 = V_g/R" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" max="1000.0" start="15.0"/>
    <Float64 name="trajectory.altitude" valueReference="39" description="Mean altitude h0" causality="parameter" variability="fixed" initial="exact" unit="m" min="-100000.0" max="100000.0" start="100.0"/>
    <Float64 name="trajectory.altitudeAmplitude" valueReference="40" description="Altitude amplitude h_c" causality="parameter" variability="fixed" initial="exact" unit="m" min="-10000.0" max="10000.0" start="5.0"/>
    <Float64 name="trajectory.centerNorth" valueReference="41" description="Orbit centre, north" causality="parameter" variability="fixed" initial="exact" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="trajectory.centerEast" valueReference="42" description="Orbit centre, east" causality="parameter" variability="fixed" initial="exact" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="trajectory.blendTime" valueReference="43" description="The initial offset to the orbit is faded out of the reference over this time (C3 blend); 0 = off" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="1000000.0" start="60.0"/>
    <String name="trajectory.kind" valueReference="44" description="Which trajectory eta_d(t) to fly: inclinedOrbit (eq. 16), line, racetrack, figureEight, file (timed waypoints), input (the trajectory.position/velocity/acceleration/jerk inputs)" causality="parameter" variability="fixed" initial="exact">
      <Start value="inclinedOrbit"/>
    </String>
    <Boolean name="trajectory.clockwise" valueReference="45" description="inclinedOrbit, racetrack: fly clockwise seen from above (the paper&apos;s orbit is counter-clockwise); figureEight: mirrored" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="trajectory.course" valueReference="46" description="line: course over ground; racetrack: course of the first straight; figureEight: direction of the long axis (0 = north)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    <Float64 name="trajectory.climbRate" valueReference="47" description="line: climb rate (negative: descent)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    <Float64 name="trajectory.length" valueReference="48" description="racetrack: length of each straight; figureEight: extent along trajectory.course" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" max="1000000.0" start="1200.0"/>
    <Float64 name="trajectory.width" valueReference="49" description="racetrack: distance between the straights; figureEight: extent across" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" max="1000000.0" start="600.0"/>
    <Float64 name="trajectory.period" valueReference="50" description="figureEight: time for the whole figure" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="10000000.0" start="230.0"/>
    <String name="trajectory.file" valueReference="51" description="file: CSV with header time,north,east,altitude (s, m, m, m); a relative path is looked up in the FMU&apos;s resources/ folder, then the working directory; file:// URIs accepted" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
    <Boolean name="trajectory.loop" valueReference="52" description="file: repeat the waypoints (the last row must return to the first point); false: a straight line at the last velocity after the last row" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="trajectory.allowInfeasible" valueReference="53" description="Fly a trajectory that fails the envelope check at fmi2ExitInitializationMode (a warning instead of an error)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="trajectory.position.north" valueReference="54" description="input: eta_d, north" causality="input" variability="continuous" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="trajectory.position.east" valueReference="55" description="input: eta_d, east" causality="input" variability="continuous" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="trajectory.position.down" valueReference="56" description="input: eta_d, down" causality="input" variability="continuous" unit="m" min="-10000000.0" max="10000000.0" start="-100.0"/>
    <Float64 name="trajectory.velocity.north" valueReference="57" description="input: eta_d&apos;, north" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="trajectory.velocity.east" valueReference="58" description="input: eta_d&apos;, east" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="trajectory.velocity.down" valueReference="59" description="input: eta_d&apos;, down" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="trajectory.acceleration.north" valueReference="60" description="input: eta_d&apos;&apos;, north" causality="input" variability="continuous" unit="m/s2" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="trajectory.acceleration.east" valueReference="61" description="input: eta_d&apos;&apos;, east" causality="input" variability="continuous" unit="m/s2" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="trajectory.acceleration.down" valueReference="62" description="input: eta_d&apos;&apos;, down" causality="input" variability="continuous" unit="m/s2" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="trajectory.jerk.north" valueReference="63" description="input: eta_d&apos;&apos;&apos;, north" causality="input" variability="continuous" unit="m/s3" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="trajectory.jerk.east" valueReference="64" description="input: eta_d&apos;&apos;&apos;, east" causality="input" variability="continuous" unit="m/s3" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="trajectory.jerk.down" valueReference="65" description="input: eta_d&apos;&apos;&apos;, down" causality="input" variability="continuous" unit="m/s3" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="trajectory.feasibilityMargin" valueReference="66" description="Smallest relative margin (limit - need)/limit of the trajectory to the envelope (airspeed, flight-path angle, bank, load factor, stall, thrust) in the declared wind, sampled at fmi2ExitInitializationMode; negative: infeasible. input: the running minimum over the samples received" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="trajectory.feasibilityMarginTime" valueReference="67" description="When the smallest margin occurs" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="envelope.minAirspeed" valueReference="68" description="Lowest design-model airspeed" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" max="1000.0" start="10.0"/>
    <Float64 name="envelope.maxAirspeed" valueReference="69" description="Highest design-model airspeed" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" max="1000.0" start="25.0"/>
    <Float64 name="envelope.maxRoll" valueReference="70" description="Largest design-model |roll| (45 deg)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="0.0" max="1.5707963267948966" start="0.7853981633974483"/>
    <Float64 name="envelope.maxFlightPathAngle" valueReference="71" description="Largest design-model |flight-path angle| (15 deg)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="0.0" max="1.5707963267948966" start="0.2617993877991494"/>
    <Float64 name="envelope.minLoadFactor" valueReference="72" description="Lowest design-model load factor" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="100.0" start="0.5"/>
    <Float64 name="envelope.maxLoadFactor" valueReference="73" description="Highest design-model load factor (also limited by stall)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="100.0" start="3.0"/>
    <Float64 name="envelope.maxRollRate" valueReference="74" description="Largest design-model |roll rate|" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.0" max="100.0" start="1.0"/>
    <Boolean name="useVelocityInput" valueReference="75" description="delta&apos; from the velocity.* inputs (true) or from successive position samples (false, for plants without velocity)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="integration.step" valueReference="76" description="Fixed RK4 step of the design model inside each communication step" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0001" max="1.0" start="0.05"/>
    <Float64 name="link.latency" valueReference="77" description="Transport delay of the commands to compensate: the design model runs this far ahead and the observer compares with it as it was this long ago; 0 = none" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="5.0" start="0.0"/>
    <Float64 name="autopilot.airspeedTimeConstant" valueReference="78" description="First-order lag of the autopilot&apos;s airspeed channel, led by V_c = V_hat + T V_hat&apos;; 0 = none" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="30.0" start="0.0"/>
    <Float64 name="autopilot.courseTimeConstant" valueReference="79" description="First-order lag of the autopilot&apos;s course channel, led by chi_c = chi_hat + T chi_hat&apos; (or T psi_hat&apos; in heading-rate form); 0 = none" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="30.0" start="0.0"/>
    <Float64 name="autopilot.altitudeTimeConstant" valueReference="80" description="First-order lag of the autopilot&apos;s altitude channel, led by h_c = h_hat + T h_hat&apos;; 0 = none" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="30.0" start="0.0"/>
    <Boolean name="autopilot.headingRateForm" valueReference="81" description="The course lag acts on the heading: the autopilot banks in proportion to the course error and turns at psi&apos; = (g/V) tan(bank), as general-aviation autopilots do" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="autopilot.courseReferenceAirspeed" valueReference="82" description="Heading-rate form: the airspeed V at which autopilot.courseTimeConstant T holds (bank per course error K = V/(g T))" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.001" max="1000.0" start="15.0"/>
    <Boolean name="autopilot.estimateLag" valueReference="83" description="Estimate the three channel time constants online from the commands sent and the measured velocity and altitude, and lead with the estimates (and the airspeed command&apos;s effect on the altitude: autopilot.estimateAirspeedToAltitude)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="estimate.airspeedTimeConstant" valueReference="84" description="Airspeed time constant the commands are led with now (told, or estimated with autopilot.estimateLag)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="estimate.courseTimeConstant" valueReference="85" description="Course time constant the commands are led with now" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="estimate.altitudeTimeConstant" valueReference="86" description="Altitude time constant the commands are led with now" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <String name="link.hold" valueReference="87" description="When the plant flies the commands sent at a communication point, compensated as the link&apos;s sample-and-hold: off (the paper&apos;s law), nextStep (held over the coming step: parallel/Jacobi masters such as libcosim and SSP runners, a real link; the model runs h/2 further ahead), sameStep (held over the step that ends there: Gauss-Seidel masters that step the controller first; the commands are the model&apos;s at the middle of the step)" causality="parameter" variability="fixed" initial="exact">
      <Start value="off"/>
    </String>
    <Int32 name="saturation" valueReference="88" description="Which limits acted in the last step, a bit set (0 = none; saturated = saturation &gt; 0): 1 airspeed, 2 flightPathAngle, 4 roll, 8 rollRate, 16 loadFactor, 32 thrust, 64 singularity guard, 128 invalid input replaced, 256 a latency/lag compensation cut" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="autopilot.airspeedSecondOrderLead" valueReference="89" description="T2 of a second-order airspeed lead V_c = V_hat + T V_hat&apos; + T2 V_r&apos;&apos; (T = autopilot.airspeedTimeConstant or its estimate, V_r&apos;&apos; the tracked reference&apos;s airspeed acceleration): the inverse of 1/(1 + T s + T2 s^2), or of any channel at the orbit&apos;s frequency w when T and T2 match its response there; 0 = first order" causality="parameter" variability="fixed" initial="exact" unit="s2" min="-900.0" max="900.0" start="0.0"/>
    <Float64 name="autopilot.courseSecondOrderLead" valueReference="90" description="T2 of a second-order course lead chi_c = chi_hat + (first-order lead) + T2 chi_r&apos;&apos; (the tracked reference&apos;s ground-track acceleration); 0 = first order" causality="parameter" variability="fixed" initial="exact" unit="s2" min="-900.0" max="900.0" start="0.0"/>
    <Float64 name="autopilot.altitudeSecondOrderLead" valueReference="91" description="T2 of a second-order altitude lead h_c = h_hat + T h_hat&apos; + T2 h_r&apos;&apos; (h_r&apos;&apos; of the tracked reference); 0 = first order" causality="parameter" variability="fixed" initial="exact" unit="s2" min="-900.0" max="900.0" start="0.0"/>
    <Float64 name="autopilot.altitudeFeedback" valueReference="92" description="Gain k of an outer loop around the autopilot&apos;s altitude hold: the altitude command is corrected by k (h_hat - h), the design model&apos;s altitude (as the aircraft flies it, link.latency ago) minus the measured one; 0 = none (the paper&apos;s open-loop altitude command)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="autopilot.altitudeIntegralGain" valueReference="93" description="Gain k_I of an integral outer loop around the autopilot&apos;s altitude hold: the altitude command is corrected by k_I times the integral of (h_hat - h), held within +-50 m; for an altitude hold that drifts by itself (docs/autopilot-compensation.md (C13)); 0 = none" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.0" max="0.1" start="0.0"/>
    <Float64 name="autopilot.airspeedToAltitudeGain" valueReference="94" description="Peak gain G_p (m of altitude per m/s of airspeed command) of the airspeed command&apos;s effect on the altitude, C(s) = G_p 2 zeta w s/(s^2 + 2 zeta w s + w^2) (the aircraft climbs as its airspeed command rises: throttle against a weak altitude hold); the altitude command is corrected by -C(s) V_c, held within +-50 m (docs/autopilot-compensation.md (C14)); 0 = none" causality="parameter" variability="fixed" initial="exact" unit="s" min="-100.0" max="100.0" start="0.0"/>
    <Float64 name="autopilot.airspeedToAltitudeFrequency" valueReference="95" description="Natural frequency w of C(s), where its gain is G_p" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.001" max="1.0" start="0.05"/>
    <Float64 name="autopilot.airspeedToAltitudeDamping" valueReference="96" description="Damping ratio zeta of C(s)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.05" max="5.0" start="0.7"/>
    <Boolean name="autopilot.estimateAirspeedToAltitude" valueReference="97" description="With autopilot.estimateLag and autopilot.airspeedToAltitudeGain 0: estimate the gain G_p of C(s) online too (its frequency and damping as given) and correct the altitude command with it once it is at least 1 m per m/s; false = the lags only" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="estimate.airspeedToAltitudeGain" valueReference="98" description="G_p of C(s) the altitude command is corrected with now (told, or estimated with autopilot.estimateLag when autopilot.airspeedToAltitudeGain is 0; 0 = none)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="airframe.mass" valueReference="99" description="Design-model mass m" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="100000.0" start="1.56"/>
    <Float64 name="airframe.wingArea" valueReference="100" description="Design-model wing area S" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0.0001" max="1000.0" start="0.2589"/>
    <Float64 name="airframe.wingSpan" valueReference="101" description="Design-model wing span b" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.01" max="100.0" start="1.4224"/>
    <Float64 name="airframe.airDensity" valueReference="102" description="Design-model air density rho" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" min="0.001" max="10.0" start="1.2682"/>
    <Float64 name="airframe.parasiticDrag" valueReference="103" description="Design-model parasitic drag coefficient C_D0" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="10.0" start="0.025"/>
    <Float64 name="airframe.oswaldEfficiency" valueReference="104" description="Design-model Oswald efficiency e of the polar C_D = C_D0 + C_L^2/(pi e AR)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.01" max="1.0" start="0.9"/>
    <Float64 name="airframe.maxLiftCoefficient" valueReference="105" description="Design-model maximum lift coefficient (stall)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.01" max="10.0" start="1.2"/>
    <Float64 name="airframe.maxThrust" valueReference="106" description="Design-model thrust limit" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" max="1000000.0" start="10.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies="0 1 2" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies="0 1 2" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="66" dependencies=""/>
    <Output valueReference="67" dependencies=""/>
    <Output valueReference="84" dependencies=""/>
    <Output valueReference="85" dependencies=""/>
    <Output valueReference="86" dependencies=""/>
    <Output valueReference="88" dependencies=""/>
    <Output valueReference="98" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies=""/>
    <InitialUnknown valueReference="11" dependencies=""/>
    <InitialUnknown valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="14" dependencies=""/>
    <InitialUnknown valueReference="15" dependencies=""/>
    <InitialUnknown valueReference="16" dependencies=""/>
    <InitialUnknown valueReference="17" dependencies=""/>
    <InitialUnknown valueReference="18" dependencies=""/>
    <InitialUnknown valueReference="19" dependencies=""/>
    <InitialUnknown valueReference="20" dependencies=""/>
    <InitialUnknown valueReference="21" dependencies=""/>
    <InitialUnknown valueReference="22" dependencies=""/>
    <InitialUnknown valueReference="23" dependencies=""/>
    <InitialUnknown valueReference="24" dependencies=""/>
    <InitialUnknown valueReference="25" dependencies=""/>
    <InitialUnknown valueReference="26" dependencies=""/>
    <InitialUnknown valueReference="27" dependencies=""/>
    <InitialUnknown valueReference="28" dependencies="0 1 2" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="29" dependencies=""/>
    <InitialUnknown valueReference="30" dependencies="0 1 2" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="31" dependencies=""/>
    <InitialUnknown valueReference="32" dependencies=""/>
    <InitialUnknown valueReference="66" dependencies=""/>
    <InitialUnknown valueReference="67" dependencies=""/>
    <InitialUnknown valueReference="84" dependencies=""/>
    <InitialUnknown valueReference="85" dependencies=""/>
    <InitialUnknown valueReference="86" dependencies=""/>
    <InitialUnknown valueReference="88" dependencies=""/>
    <InitialUnknown valueReference="98" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
