<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="UavPlant6Dof" instantiationToken="{f7d4f851-cc37-12ac-0c79-abd3bce31694}" description="Aerosonde UAV as a rigid-body 6-DOF aircraft (quaternion attitude, stall, propeller; Beard and McLain) with a successive-loop-closure airspeed, course and altitude autopilot" generationTool="uav-track-fmu 0.1.0" version="0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="UavPlant6Dof" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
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
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
    </Unit>
    <Unit name="rad/(m.s)">
      <BaseUnit m="-1" s="-1" rad="1"/>
    </Unit>
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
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
    <Float64 name="time" valueReference="70" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="command.airspeed" valueReference="0" description="Airspeed command V_a^c (clamped to autopilot.minAirspeedCommand..maxAirspeedCommand)" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="25.0"/>
    <Float64 name="command.course" valueReference="1" description="Ground-track course command chi^c; any angle, the error is wrapped to +-pi" causality="input" variability="continuous" unit="rad" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="command.altitude" valueReference="2" description="Altitude command h^c = -p_d^c" causality="input" variability="continuous" unit="m" min="-100000.0" max="100000.0" start="100.0"/>
    <Float64 name="position.north" valueReference="3" description="North position p_n" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="position.east" valueReference="4" description="East position p_e" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="position.down" valueReference="5" description="Down position p_d" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="velocity.north" valueReference="6" description="Ground velocity, north" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="velocity.east" valueReference="7" description="Ground velocity, east" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="velocity.down" valueReference="8" description="Ground velocity, down" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="wind.north" valueReference="9" description="Wind estimate (2 s low-pass of the wind at the aircraft), north" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="wind.east" valueReference="10" description="Wind estimate, east" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="wind.down" valueReference="11" description="Wind estimate, down" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="airspeed" valueReference="12" description="Airspeed V_a" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="course" valueReference="13" description="Ground-track course chi in (-pi, pi]" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="heading" valueReference="14" description="Heading = yaw psi in (-pi, pi]" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="flightPathAngle" valueReference="15" description="Air-mass flight-path angle gamma_a" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="roll" valueReference="16" description="Roll angle phi" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="altitude" valueReference="17" description="Altitude h = -p_d" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="thrust" valueReference="18" description="Propeller thrust T_p" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="loadFactor" valueReference="19" description="Lift / (m g)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="pitch" valueReference="20" description="Pitch angle theta" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="yaw" valueReference="21" description="Yaw angle psi in (-pi, pi]" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="rollRate" valueReference="22" description="Body roll rate p" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="pitchRate" valueReference="23" description="Body pitch rate q" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="yawRate" valueReference="24" description="Body yaw rate r" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="angleOfAttack" valueReference="25" description="Angle of attack alpha" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="sideslip" valueReference="26" description="Sideslip angle beta" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="surface.elevator" valueReference="27" description="Elevator delta_e after saturation (positive trailing edge down)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="surface.aileron" valueReference="28" description="Aileron delta_a after saturation" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="surface.rudder" valueReference="29" description="Rudder delta_r after saturation" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="throttle" valueReference="30" description="Throttle delta_t in [0, 1]" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="trim.alpha" valueReference="31" description="Trim angle of attack (= pitch) at the initial airspeed" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="trim.elevator" valueReference="32" description="Trim elevator" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="trim.throttle" valueReference="33" description="Trim throttle" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="trim.residual" valueReference="34" description="Norm of the six body accelerations at the trim solution (m/s2 and rad/s2)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="trim.aPhi1" valueReference="35" description="a_phi1 of phi/delta_a = a_phi2/(s(s + a_phi1)) at the trim" causality="output" variability="continuous" initial="calculated" unit="1/s"/>
    <Float64 name="trim.aPhi2" valueReference="36" description="a_phi2 at the trim" causality="output" variability="continuous" initial="calculated" unit="1/s2"/>
    <Float64 name="trim.aTheta1" valueReference="37" description="a_theta1 of theta/delta_e = a_theta3/(s2 + a_theta1 s + a_theta2)" causality="output" variability="continuous" initial="calculated" unit="1/s"/>
    <Float64 name="trim.aTheta2" valueReference="38" description="a_theta2 at the trim" causality="output" variability="continuous" initial="calculated" unit="1/s2"/>
    <Float64 name="trim.aTheta3" valueReference="39" description="a_theta3 at the trim" causality="output" variability="continuous" initial="calculated" unit="1/s2"/>
    <Float64 name="trim.aV1" valueReference="40" description="a_V1 of V_a/delta_t = a_V2/(s + a_V1) at the trim" causality="output" variability="continuous" initial="calculated" unit="1/s"/>
    <Float64 name="trim.aV2" valueReference="41" description="a_V2 at the trim" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="environment.windNorth" valueReference="42" description="Steady wind w_n, north (the paper: 0)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    <Float64 name="environment.windEast" valueReference="43" description="Steady wind w_e, east (the paper: 3, i.e. from the west)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    <Float64 name="environment.windDown" valueReference="44" description="Steady wind w_d, down" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    <Boolean name="environment.turbulence" valueReference="45" description="Dryden turbulence (MIL-F-8785C, low altitude) on top of the steady wind" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="environment.turbulenceSeed" valueReference="46" description="Seed of the turbulence noise; equal seeds give identical gusts" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="1"/>
    <Float64 name="environment.turbulenceW20" valueReference="47" description="Wind speed at 20 ft, W20 (turbulence intensity; 15 kt = light)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" max="51.44444444444445" start="7.716"/>
    <Float64 name="initial.north" valueReference="48" description="Initial north position" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1000000.0" max="1000000.0" start="-60.0"/>
    <Float64 name="initial.east" valueReference="49" description="Initial east position" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1000000.0" max="1000000.0" start="-40.0"/>
    <Float64 name="initial.altitude" valueReference="50" description="Initial altitude" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1000000.0" max="1000000.0" start="100.0"/>
    <Float64 name="initial.airspeed" valueReference="51" description="Initial airspeed; the aircraft is trimmed for level flight at it (fmi2Error names the condition when no trim exists: stall, a saturated surface or throttle)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="5.0" max="60.0" start="25.0"/>
    <Float64 name="initial.heading" valueReference="52" description="Initial heading (0 = north)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="link.latency" valueReference="53" description="Transport delay of the three commands on their way to the autopilot (0 = none), rounded to the internal step (0.01 s for the Aerosonde); with a delay the communication step must be a multiple of it" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="5.0" start="0.0"/>
    <Float64 name="autopilot.roll.kp" valueReference="54" description="Aileron from roll: proportional gain (designed: omega_phi^2/a_phi2, omega_phi = 15 rad/s)" causality="parameter" variability="fixed" initial="exact" unit="1" min="-1000.0" max="1000.0" start="1.719084"/>
    <Float64 name="autopilot.roll.kd" valueReference="55" description="Aileron from roll: roll-rate gain ((2 zeta omega_phi - a_phi1)/a_phi2, zeta = 0.9)" causality="parameter" variability="fixed" initial="exact" unit="s" min="-1000.0" max="1000.0" start="0.03339721"/>
    <Float64 name="autopilot.course.kp" valueReference="56" description="Roll from course: proportional gain (2 zeta omega_chi V/g, omega_chi = omega_phi/15)" causality="parameter" variability="fixed" initial="exact" unit="1" min="-1000.0" max="1000.0" start="5.098581"/>
    <Float64 name="autopilot.course.ki" valueReference="57" description="Roll from course: integral gain (omega_chi^2 V/g)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="-1000.0" max="1000.0" start="2.549291"/>
    <Float64 name="autopilot.maxRoll" valueReference="58" description="Largest roll command (45 deg)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="0.0" max="1.5" start="0.7853981633974483"/>
    <Float64 name="autopilot.yawDamper.kr" valueReference="59" description="Yaw damper: rudder per washed-out yaw rate (Dutch roll to zeta 0.5)" causality="parameter" variability="fixed" initial="exact" unit="s" min="-1000.0" max="1000.0" start="0.1015472"/>
    <Float64 name="autopilot.yawDamper.washout" valueReference="60" description="Yaw damper: washout corner frequency p_wo" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.0" max="1000.0" start="0.45"/>
    <Float64 name="autopilot.pitch.kp" valueReference="61" description="Elevator from pitch: proportional gain ((omega_theta^2 - a_theta2)/a_theta3, omega_theta = 15 rad/s)" causality="parameter" variability="fixed" initial="exact" unit="1" min="-1000.0" max="1000.0" start="-3.462872"/>
    <Float64 name="autopilot.pitch.kd" valueReference="62" description="Elevator from pitch: pitch-rate gain ((2 zeta omega_theta - a_theta1)/a_theta3, zeta = 0.8)" causality="parameter" variability="fixed" initial="exact" unit="s" min="-1000.0" max="1000.0" start="-0.5179735"/>
    <Float64 name="autopilot.altitude.kp" valueReference="63" description="Pitch from altitude: proportional gain (2 zeta omega_h/(K_theta_DC V), omega_h = omega_theta/20)" causality="parameter" variability="fixed" initial="exact" unit="rad/m" min="-1000.0" max="1000.0" start="0.1079546"/>
    <Float64 name="autopilot.altitude.ki" valueReference="64" description="Pitch from altitude: integral gain (omega_h^2/(K_theta_DC V))" causality="parameter" variability="fixed" initial="exact" unit="rad/(m.s)" min="-1000.0" max="1000.0" start="0.04048297"/>
    <Float64 name="autopilot.maxPitch" valueReference="65" description="Largest |pitch command| (15 deg)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="0.0" max="1.5" start="0.2617993877991494"/>
    <Float64 name="autopilot.airspeed.kp" valueReference="66" description="Throttle from airspeed: proportional gain ((2 zeta omega_V - a_V1)/a_V2, omega_V = 0.8 rad/s)" causality="parameter" variability="fixed" initial="exact" unit="s/m" min="-1000.0" max="1000.0" start="0.1375162"/>
    <Float64 name="autopilot.airspeed.ki" valueReference="67" description="Throttle from airspeed: integral gain (omega_V^2/a_V2)" causality="parameter" variability="fixed" initial="exact" unit="1/m" min="-1000.0" max="1000.0" start="0.06750157"/>
    <Float64 name="autopilot.minAirspeedCommand" valueReference="68" description="Airspeed commands below this are raised to it (stall 11.3 m/s)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" max="100.0" start="15.0"/>
    <Float64 name="autopilot.maxAirspeedCommand" valueReference="69" description="Airspeed commands above this are lowered to it (top speed about 33 m/s)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" max="100.0" start="32.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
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
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies=""/>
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
    <InitialUnknown valueReference="28" dependencies=""/>
    <InitialUnknown valueReference="29" dependencies=""/>
    <InitialUnknown valueReference="30" dependencies=""/>
    <InitialUnknown valueReference="31" dependencies=""/>
    <InitialUnknown valueReference="32" dependencies=""/>
    <InitialUnknown valueReference="33" dependencies=""/>
    <InitialUnknown valueReference="34" dependencies=""/>
    <InitialUnknown valueReference="35" dependencies=""/>
    <InitialUnknown valueReference="36" dependencies=""/>
    <InitialUnknown valueReference="37" dependencies=""/>
    <InitialUnknown valueReference="38" dependencies=""/>
    <InitialUnknown valueReference="39" dependencies=""/>
    <InitialUnknown valueReference="40" dependencies=""/>
    <InitialUnknown valueReference="41" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
