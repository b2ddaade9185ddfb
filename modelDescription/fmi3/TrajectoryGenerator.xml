<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="TrajectoryGenerator" instantiationToken="{53432398-6612-918e-6a12-538b6ccedc3e}" description="Emits a figure-eight (lemniscate of Gerono) as eta_d and its first three derivatives, for TrackingController&apos;s trajectory.kind = input" generationTool="uav-track-fmu 0.1.0" version="0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="TrajectoryGenerator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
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
    <Float64 name="time" valueReference="21" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="figureEight.length" valueReference="0" description="Extent along figureEight.course (2a)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" max="1000000.0" start="1200.0"/>
    <Float64 name="figureEight.width" valueReference="1" description="Extent across (b)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" max="1000000.0" start="600.0"/>
    <Float64 name="figureEight.period" valueReference="2" description="Time for the whole figure" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="10000000.0" start="230.0"/>
    <Float64 name="figureEight.altitude" valueReference="3" description="Mean altitude h0" causality="parameter" variability="fixed" initial="exact" unit="m" min="-100000.0" max="100000.0" start="100.0"/>
    <Float64 name="figureEight.altitudeAmplitude" valueReference="4" description="Altitude amplitude h_c (0 = level)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="figureEight.centerNorth" valueReference="5" description="Centre, north" causality="parameter" variability="fixed" initial="exact" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="figureEight.centerEast" valueReference="6" description="Centre, east" causality="parameter" variability="fixed" initial="exact" unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <Float64 name="figureEight.course" valueReference="7" description="Direction of the long axis (0 = north)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    <Boolean name="figureEight.clockwise" valueReference="8" description="Mirror the figure" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="trajectory.position.north" valueReference="9" description="eta_d, north" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="trajectory.position.east" valueReference="10" description="eta_d, east" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="trajectory.position.down" valueReference="11" description="eta_d, down" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="trajectory.velocity.north" valueReference="12" description="eta_d&apos;, north" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="trajectory.velocity.east" valueReference="13" description="eta_d&apos;, east" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="trajectory.velocity.down" valueReference="14" description="eta_d&apos;, down" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="trajectory.acceleration.north" valueReference="15" description="eta_d&apos;&apos;, north" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="trajectory.acceleration.east" valueReference="16" description="eta_d&apos;&apos;, east" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="trajectory.acceleration.down" valueReference="17" description="eta_d&apos;&apos;, down" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="trajectory.jerk.north" valueReference="18" description="eta_d&apos;&apos;&apos;, north" causality="output" variability="continuous" initial="calculated" unit="m/s3"/>
    <Float64 name="trajectory.jerk.east" valueReference="19" description="eta_d&apos;&apos;&apos;, east" causality="output" variability="continuous" initial="calculated" unit="m/s3"/>
    <Float64 name="trajectory.jerk.down" valueReference="20" description="eta_d&apos;&apos;&apos;, down" causality="output" variability="continuous" initial="calculated" unit="m/s3"/>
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
  </ModelStructure>
</fmiModelDescription>
