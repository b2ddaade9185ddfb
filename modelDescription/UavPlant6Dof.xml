<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="UavPlant6Dof" guid="{f7d4f851-cc37-12ac-0c79-abd3bce31694}" description="Aerosonde UAV as a rigid-body 6-DOF aircraft (quaternion attitude, stall, propeller; Beard and McLain) with a successive-loop-closure airspeed, course and altitude autopilot" generationTool="uav-track-fmu 0.1.0" version="0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="UavPlant6Dof" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <ScalarVariable name="command.airspeed" valueReference="0" description="Airspeed command V_a^c (clamped to autopilot.minAirspeedCommand..maxAirspeedCommand)" causality="input" variability="continuous">
      <Real unit="m/s" min="-1000.0" max="1000.0" start="25.0"/>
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
    <ScalarVariable name="wind.north" valueReference="9" description="Wind estimate (2 s low-pass of the wind at the aircraft), north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind.east" valueReference="10" description="Wind estimate, east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind.down" valueReference="11" description="Wind estimate, down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="airspeed" valueReference="12" description="Airspeed V_a" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="course" valueReference="13" description="Ground-track course chi in (-pi, pi]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="heading" valueReference="14" description="Heading = yaw psi in (-pi, pi]" causality="output" variability="continuous" initial="calculated">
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
    <ScalarVariable name="thrust" valueReference="18" description="Propeller thrust T_p" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="loadFactor" valueReference="19" description="Lift / (m g)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pitch" valueReference="20" description="Pitch angle theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="yaw" valueReference="21" description="Yaw angle psi in (-pi, pi]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rollRate" valueReference="22" description="Body roll rate p" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="pitchRate" valueReference="23" description="Body pitch rate q" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="yawRate" valueReference="24" description="Body yaw rate r" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="angleOfAttack" valueReference="25" description="Angle of attack alpha" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sideslip" valueReference="26" description="Sideslip angle beta" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="surface.elevator" valueReference="27" description="Elevator delta_e after saturation (positive trailing edge down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="surface.aileron" valueReference="28" description="Aileron delta_a after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="surface.rudder" valueReference="29" description="Rudder delta_r after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="throttle" valueReference="30" description="Throttle delta_t in [0, 1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="trim.alpha" valueReference="31" description="Trim angle of attack (= pitch) at the initial airspeed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="trim.elevator" valueReference="32" description="Trim elevator" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="trim.throttle" valueReference="33" description="Trim throttle" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="trim.residual" valueReference="34" description="Norm of the six body accelerations at the trim solution (m/s2 and rad/s2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="trim.aPhi1" valueReference="35" description="a_phi1 of phi/delta_a = a_phi2/(s(s + a_phi1)) at the trim" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="trim.aPhi2" valueReference="36" description="a_phi2 at the trim" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s2"/>
    </ScalarVariable>
    <ScalarVariable name="trim.aTheta1" valueReference="37" description="a_theta1 of theta/delta_e = a_theta3/(s2 + a_theta1 s + a_theta2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="trim.aTheta2" valueReference="38" description="a_theta2 at the trim" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s2"/>
    </ScalarVariable>
    <ScalarVariable name="trim.aTheta3" valueReference="39" description="a_theta3 at the trim" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s2"/>
    </ScalarVariable>
    <ScalarVariable name="trim.aV1" valueReference="40" description="a_V1 of V_a/delta_t = a_V2/(s + a_V1) at the trim" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="trim.aV2" valueReference="41" description="a_V2 at the trim" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="environment.windNorth" valueReference="42" description="Steady wind w_n, north (the paper: 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="environment.windEast" valueReference="43" description="Steady wind w_e, east (the paper: 3, i.e. from the west)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="environment.windDown" valueReference="44" description="Steady wind w_d, down" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="environment.turbulence" valueReference="45" description="Dryden turbulence (MIL-F-8785C, low altitude) on top of the steady wind" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="environment.turbulenceSeed" valueReference="46" description="Seed of the turbulence noise; equal seeds give identical gusts" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="environment.turbulenceW20" valueReference="47" description="Wind speed at 20 ft, W20 (turbulence intensity; 15 kt = light)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="51.44444444444445" start="7.716"/>
    </ScalarVariable>
    <ScalarVariable name="initial.north" valueReference="48" description="Initial north position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="-60.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.east" valueReference="49" description="Initial east position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="-40.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.altitude" valueReference="50" description="Initial altitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.airspeed" valueReference="51" description="Initial airspeed; the aircraft is trimmed for level flight at it (fmi2Error names the condition when no trim exists: stall, a saturated surface or throttle)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="5.0" max="60.0" start="25.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.heading" valueReference="52" description="Initial heading (0 = north)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link.latency" valueReference="53" description="Transport delay of the three commands on their way to the autopilot (0 = none), rounded to the internal step (0.01 s for the Aerosonde); with a delay the communication step must be a multiple of it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="5.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.roll.kp" valueReference="54" description="Aileron from roll: proportional gain (designed: omega_phi^2/a_phi2, omega_phi = 15 rad/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-1000.0" max="1000.0" start="1.719084"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.roll.kd" valueReference="55" description="Aileron from roll: roll-rate gain ((2 zeta omega_phi - a_phi1)/a_phi2, zeta = 0.9)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1000.0" max="1000.0" start="0.03339721"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.course.kp" valueReference="56" description="Roll from course: proportional gain (2 zeta omega_chi V/g, omega_chi = omega_phi/15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-1000.0" max="1000.0" start="5.098581"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.course.ki" valueReference="57" description="Roll from course: integral gain (omega_chi^2 V/g)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="-1000.0" max="1000.0" start="2.549291"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.maxRoll" valueReference="58" description="Largest roll command (45 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" max="1.5" start="0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.yawDamper.kr" valueReference="59" description="Yaw damper: rudder per washed-out yaw rate (Dutch roll to zeta 0.5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1000.0" max="1000.0" start="0.1015472"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.yawDamper.washout" valueReference="60" description="Yaw damper: washout corner frequency p_wo" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="0.45"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.pitch.kp" valueReference="61" description="Elevator from pitch: proportional gain ((omega_theta^2 - a_theta2)/a_theta3, omega_theta = 15 rad/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-1000.0" max="1000.0" start="-3.462872"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.pitch.kd" valueReference="62" description="Elevator from pitch: pitch-rate gain ((2 zeta omega_theta - a_theta1)/a_theta3, zeta = 0.8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1000.0" max="1000.0" start="-0.5179735"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.altitude.kp" valueReference="63" description="Pitch from altitude: proportional gain (2 zeta omega_h/(K_theta_DC V), omega_h = omega_theta/20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" min="-1000.0" max="1000.0" start="0.1079546"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.altitude.ki" valueReference="64" description="Pitch from altitude: integral gain (omega_h^2/(K_theta_DC V))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/(m.s)" min="-1000.0" max="1000.0" start="0.04048297"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.maxPitch" valueReference="65" description="Largest |pitch command| (15 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" max="1.5" start="0.2617993877991494"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.airspeed.kp" valueReference="66" description="Throttle from airspeed: proportional gain ((2 zeta omega_V - a_V1)/a_V2, omega_V = 0.8 rad/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" min="-1000.0" max="1000.0" start="0.1375162"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.airspeed.ki" valueReference="67" description="Throttle from airspeed: integral gain (omega_V^2/a_V2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="-1000.0" max="1000.0" start="0.06750157"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.minAirspeedCommand" valueReference="68" description="Airspeed commands below this are raised to it (stall 11.3 m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="15.0"/>
    </ScalarVariable>
    <ScalarVariable name="autopilot.maxAirspeedCommand" valueReference="69" description="Airspeed commands above this are lowered to it (top speed about 33 m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="32.0"/>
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
      <Unknown index="21" dependencies="" dependenciesKind=""/>
      <Unknown index="22" dependencies="" dependenciesKind=""/>
      <Unknown index="23" dependencies="" dependenciesKind=""/>
      <Unknown index="24" dependencies="" dependenciesKind=""/>
      <Unknown index="25" dependencies="" dependenciesKind=""/>
      <Unknown index="26" dependencies="" dependenciesKind=""/>
      <Unknown index="27" dependencies="" dependenciesKind=""/>
      <Unknown index="28" dependencies="" dependenciesKind=""/>
      <Unknown index="29" dependencies="" dependenciesKind=""/>
      <Unknown index="30" dependencies="" dependenciesKind=""/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
      <Unknown index="32" dependencies="" dependenciesKind=""/>
      <Unknown index="33" dependencies="" dependenciesKind=""/>
      <Unknown index="34" dependencies="" dependenciesKind=""/>
      <Unknown index="35" dependencies="" dependenciesKind=""/>
      <Unknown index="36" dependencies="" dependenciesKind=""/>
      <Unknown index="37" dependencies="" dependenciesKind=""/>
      <Unknown index="38" dependencies="" dependenciesKind=""/>
      <Unknown index="39" dependencies="" dependenciesKind=""/>
      <Unknown index="40" dependencies="" dependenciesKind=""/>
      <Unknown index="41" dependencies="" dependenciesKind=""/>
      <Unknown index="42" dependencies="" dependenciesKind=""/>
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
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
