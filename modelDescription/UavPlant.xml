<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="UavPlant" guid="{1b3f024b-3158-c821-8221-cb9f94e65590}" description="Fixed-wing UAV (Zagi-class point mass, coordinated flight, eqs. 17-23 of Sun, Beard and Pack) with an airspeed, course and altitude hold autopilot" generationTool="uav-track-fmu 0.1.0" version="0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="UavPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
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
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <ScalarVariable name="command.airspeed" valueReference="0" description="Airspeed command V_a^c to the autopilot (clamped to the autopilot&apos;s [10, 25] m/s)" causality="input" variability="continuous">
      <Real unit="m/s" min="-1000.0" max="1000.0" start="15.0"/>
    </ScalarVariable>
    <ScalarVariable name="command.course" valueReference="1" description="Ground-track course command chi^c; any angle, the error is wrapped to +-pi" causality="input" variability="continuous">
      <Real unit="rad" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="command.altitude" valueReference="2" description="Altitude command h^c = -p_d^c" causality="input" variability="continuous">
      <Real unit="m" min="-100000.0" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="position.north" valueReference="3" description="North position p_n" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="position.east" valueReference="4" description="East position p_e" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="position.down" valueReference="5" description="Down position p_d" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.north" valueReference="6" description="Ground velocity, north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.east" valueReference="7" description="Ground velocity, east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.down" valueReference="8" description="Ground velocity, down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind.north" valueReference="9" description="Autopilot&apos;s wind estimate, north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind.east" valueReference="10" description="Autopilot&apos;s wind estimate, east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind.down" valueReference="11" description="Autopilot&apos;s wind estimate, down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="airspeed" valueReference="12" description="Airspeed V_a" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="course" valueReference="13" description="Ground-track course chi in (-pi, pi]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="heading" valueReference="14" description="Heading psi in (-pi, pi]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="flightPathAngle" valueReference="15" description="Air-mass flight-path angle gamma_a" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="roll" valueReference="16" description="Roll angle phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="altitude" valueReference="17" description="Altitude h = -p_d" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="thrust" valueReference="18" description="Thrust u_tau" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="loadFactor" valueReference="19" description="Load factor u_n = L/(m g)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="environment.windNorth" valueReference="20" description="Steady wind w_n, north (the paper: 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="environment.windEast" valueReference="21" description="Steady wind w_e, east (the paper: 3, i.e. from the west)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="environment.windDown" valueReference="22" description="Steady wind w_d, down" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="environment.turbulence" valueReference="23" description="Dryden turbulence (MIL-F-8785C, low altitude) on top of the steady wind" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="environment.turbulenceSeed" valueReference="24" description="Seed of the turbulence noise; equal seeds give identical gusts" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="environment.turbulenceW20" valueReference="25" description="Wind speed at 20 ft, W20 (turbulence intensity; 15 kt = light)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="51.44444444444445" start="7.716"/>
    </ScalarVariable>
    <ScalarVariable name="initial.north" valueReference="26" description="Initial north position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="-60.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.east" valueReference="27" description="Initial east position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="-40.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.altitude" valueReference="28" description="Initial altitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.airspeed" valueReference="29" description="Initial airspeed (trimmed level flight)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="8.0" max="40.0" start="15.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.heading" valueReference="30" description="Initial heading (0 = north)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link.latency" valueReference="31" description="Transport delay of the three commands on their way to the autopilot (0 = none), rounded to the 0.01 s internal step; with a delay the communication step must be a multiple of 0.01 s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="5.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.kind" valueReference="32" description="Which autopilot flies: 0 = successive loop closure (PI loops, type-2 course hold, no steady lag on a course ramp; the default), 1 = general aviation (bank = autopilot.generalAviation.bankPerCourseError x course error, no integral, no feed-forward; rate-limited climb command; airspeed by throttle)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.generalAviation.bankPerCourseError" valueReference="33" description="General-aviation autopilot: bank command K per rad of wrapped course error; course time constant T = V/(g K), 5 s at 15 m/s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="100.0" start="0.3059148638933785"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.generalAviation.maxBank" valueReference="34" description="General-aviation autopilot: bank limit (30 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.001" max="1.0471975511965976" start="0.5235987755982988"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.generalAviation.climbRatePerAltitudeError" valueReference="35" description="General-aviation autopilot: climb-rate command K_h per m of altitude error (time constant 1/K_h)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.generalAviation.maxClimbRate" valueReference="36" description="General-aviation autopilot: limit of the climb- and descent-rate command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.001" max="50.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.generalAviation.airspeedGain" valueReference="37" description="General-aviation autopilot: throttle gain k_V, V_a&apos; = k_V (V_c - V_a) (time constant 1/k_V)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.mass" valueReference="38" description="Airframe mass m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="100000.0" start="1.56"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.wingArea" valueReference="39" description="Airframe wing area S" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.0001" max="1000.0" start="0.2589"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.wingSpan" valueReference="40" description="Airframe wing span b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="100.0" start="1.4224"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.airDensity" valueReference="41" description="Airframe air density rho" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.001" max="10.0" start="1.2682"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.parasiticDrag" valueReference="42" description="Airframe parasitic drag coefficient C_D0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.025"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.oswaldEfficiency" valueReference="43" description="Airframe Oswald efficiency e of the polar C_D = C_D0 + C_L^2/(pi e AR)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="1.0" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.maxLiftCoefficient" valueReference="44" description="Airframe maximum lift coefficient (stall)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="10.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="airframe.maxThrust" valueReference="45" description="Airframe thrust limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" max="1000000.0" start="10.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="" dependenciesKind=""/>
      <Unknown index="5" dependencies="" dependenciesKind=""/>
      <Unknown index="6" dependencies="" dependenciesKind=""/>
      <Unknown index="7" dependencies="" dependenciesKind=""/>
      <Unknown index="8" dependencies="" dependenciesKind=""/>
      <Unknown index="9" dependencies="" dependenciesKind=""/>
      <Unknown index="10" dependencies="" dependenciesKind=""/>
      <Unknown index="11" dependencies="" dependenciesKind=""/>
      <Unknown index="12" dependencies="" dependenciesKind=""/>
      <Unknown index="13" dependencies="" dependenciesKind=""/>
      <Unknown index="14" dependencies="" dependenciesKind=""/>
      <Unknown index="15" dependencies="" dependenciesKind=""/>
      <Unknown index="16" dependencies="" dependenciesKind=""/>
      <Unknown index="17" dependencies="" dependenciesKind=""/>
      <Unknown index="18" dependencies="" dependenciesKind=""/>
      <Unknown index="19" dependencies="" dependenciesKind=""/>
      <Unknown index="20" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
