<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="UavPlant" instantiationToken="{1b3f024b-3158-c821-8221-cb9f94e65590}" description="Fixed-wing UAV (Zagi-class point mass, coordinated flight, eqs. 17-23 of Sun, Beard and Pack) with an airspeed, course and altitude hold autopilot" generationTool="uav-track-fmu 0.1.0" version="0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="UavPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <Float64 name="time" valueReference="46" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="command.airspeed" valueReference="0" description="Airspeed command V_a^c to the autopilot (clamped to the autopilot&apos;s [10, 25] m/s)" causality="input" variability="continuous" unit="m/s" min="-1000.0" max="1000.0" start="15.0"/>
    <Float64 name="command.course" valueReference="1" description="Ground-track course command chi^c; any angle, the error is wrapped to +-pi" causality="input" variability="continuous" unit="rad" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="command.altitude" valueReference="2" description="Altitude command h^c = -p_d^c" causality="input" variability="continuous" unit="m" min="-100000.0" max="100000.0" start="100.0"/>
    <Float64 name="position.north" valueReference="3" description="North position p_n" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="position.east" valueReference="4" description="East position p_e" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="position.down" valueReference="5" description="Down position p_d" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="velocity.north" valueReference="6" description="Ground velocity, north" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="velocity.east" valueReference="7" description="Ground velocity, east" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="velocity.down" valueReference="8" description="Ground velocity, down" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="wind.north" valueReference="9" description="Autopilot&apos;s wind estimate, north" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="wind.east" valueReference="10" description="Autopilot&apos;s wind estimate, east" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="wind.down" valueReference="11" description="Autopilot&apos;s wind estimate, down" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="airspeed" valueReference="12" description="Airspeed V_a" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="course" valueReference="13" description="Ground-track course chi in (-pi, pi]" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="heading" valueReference="14" description="Heading psi in (-pi, pi]" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="flightPathAngle" valueReference="15" description="Air-mass flight-path angle gamma_a" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="roll" valueReference="16" description="Roll angle phi" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="altitude" valueReference="17" description="Altitude h = -p_d" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="thrust" valueReference="18" description="Thrust u_tau" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="loadFactor" valueReference="19" description="Load factor u_n = L/(m g)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="environment.windNorth" valueReference="20" description="Steady wind w_n, north (the paper: 0)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    <Float64 name="environment.windEast" valueReference="21" description="Steady wind w_e, east (the paper: 3, i.e. from the west)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    <Float64 name="environment.windDown" valueReference="22" description="Steady wind w_d, down" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    <Boolean name="environment.turbulence" valueReference="23" description="Dryden turbulence (MIL-F-8785C, low altitude) on top of the steady wind" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="environment.turbulenceSeed" valueReference="24" description="Seed of the turbulence noise; equal seeds give identical gusts" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="1"/>
    <Float64 name="environment.turbulenceW20" valueReference="25" description="Wind speed at 20 ft, W20 (turbulence intensity; 15 kt = light)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" max="51.44444444444445" start="7.716"/>
    <Float64 name="initial.north" valueReference="26" description="Initial north position" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1000000.0" max="1000000.0" start="-60.0"/>
    <Float64 name="initial.east" valueReference="27" description="Initial east position" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1000000.0" max="1000000.0" start="-40.0"/>
    <Float64 name="initial.altitude" valueReference="28" description="Initial altitude" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1000000.0" max="1000000.0" start="100.0"/>
    <Float64 name="initial.airspeed" valueReference="29" description="Initial airspeed (trimmed level flight)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="8.0" max="40.0" start="15.0"/>
    <Float64 name="initial.heading" valueReference="30" description="Initial heading (0 = north)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="link.latency" valueReference="31" description="Transport delay of the three commands on their way to the autopilot (0 = none), rounded to the 0.01 s internal step; with a delay the communication step must be a multiple of 0.01 s" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="5.0" start="0.0"/>
    <Int32 name="autopilot.kind" valueReference="32" description="Which autopilot flies: 0 = successive loop closure (PI loops, type-2 course hold, no steady lag on a course ramp; the default), 1 = general aviation (bank = autopilot.generalAviation.bankPerCourseError x course error, no integral, no feed-forward; rate-limited climb command; airspeed by throttle)" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="autopilot.generalAviation.bankPerCourseError" valueReference="33" description="General-aviation autopilot: bank command K per rad of wrapped course error; course time constant T = V/(g K), 5 s at 15 m/s" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.001" max="100.0" start="0.3059148638933785"/>
    <Float64 name="autopilot.generalAviation.maxBank" valueReference="34" description="General-aviation autopilot: bank limit (30 deg)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="0.001" max="1.0471975511965976" start="0.5235987755982988"/>
    <Float64 name="autopilot.generalAviation.climbRatePerAltitudeError" valueReference="35" description="General-aviation autopilot: climb-rate command K_h per m of altitude error (time constant 1/K_h)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100.0" start="0.2"/>
    <Float64 name="autopilot.generalAviation.maxClimbRate" valueReference="36" description="General-aviation autopilot: limit of the climb- and descent-rate command" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.001" max="50.0" start="2.0"/>
    <Float64 name="autopilot.generalAviation.airspeedGain" valueReference="37" description="General-aviation autopilot: throttle gain k_V, V_a&apos; = k_V (V_c - V_a) (time constant 1/k_V)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100.0" start="0.5"/>
    <Float64 name="airframe.mass" valueReference="38" description="Airframe mass m" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="100000.0" start="1.56"/>
    <Float64 name="airframe.wingArea" valueReference="39" description="Airframe wing area S" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0.0001" max="1000.0" start="0.2589"/>
    <Float64 name="airframe.wingSpan" valueReference="40" description="Airframe wing span b" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.01" max="100.0" start="1.4224"/>
    <Float64 name="airframe.airDensity" valueReference="41" description="Airframe air density rho" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" min="0.001" max="10.0" start="1.2682"/>
    <Float64 name="airframe.parasiticDrag" valueReference="42" description="Airframe parasitic drag coefficient C_D0" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="10.0" start="0.025"/>
    <Float64 name="airframe.oswaldEfficiency" valueReference="43" description="Airframe Oswald efficiency e of the polar C_D = C_D0 + C_L^2/(pi e AR)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.01" max="1.0" start="0.9"/>
    <Float64 name="airframe.maxLiftCoefficient" valueReference="44" description="Airframe maximum lift coefficient (stall)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.01" max="10.0" start="1.2"/>
    <Float64 name="airframe.maxThrust" valueReference="45" description="Airframe thrust limit" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" max="1000000.0" start="10.0"/>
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
  </ModelStructure>
</fmiModelDescription>
