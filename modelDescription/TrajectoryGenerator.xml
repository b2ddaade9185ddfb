<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TrajectoryGenerator" guid="{53432398-6612-918e-6a12-538b6ccedc3e}" description="Emits a figure-eight (lemniscate of Gerono) as eta_d and its first three derivatives, for TrackingController&apos;s trajectory.kind = input" generationTool="uav-track-fmu 0.1.0" version="0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TrajectoryGenerator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <ScalarVariable name="figureEight.length" valueReference="0" description="Extent along figureEight.course (2a)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" max="1000000.0" start="1200.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.width" valueReference="1" description="Extent across (b)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" max="1000000.0" start="600.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.period" valueReference="2" description="Time for the whole figure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10000000.0" start="230.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.altitude" valueReference="3" description="Mean altitude h0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-100000.0" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.altitudeAmplitude" valueReference="4" description="Altitude amplitude h_c (0 = level)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.centerNorth" valueReference="5" description="Centre, north" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.centerEast" valueReference="6" description="Centre, east" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.course" valueReference="7" description="Direction of the long axis (0 = north)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="figureEight.clockwise" valueReference="8" description="Mirror the figure" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.position.north" valueReference="9" description="eta_d, north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.position.east" valueReference="10" description="eta_d, east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.position.down" valueReference="11" description="eta_d, down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.velocity.north" valueReference="12" description="eta_d&apos;, north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.velocity.east" valueReference="13" description="eta_d&apos;, east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.velocity.down" valueReference="14" description="eta_d&apos;, down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.acceleration.north" valueReference="15" description="eta_d&apos;&apos;, north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.acceleration.east" valueReference="16" description="eta_d&apos;&apos;, east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.acceleration.down" valueReference="17" description="eta_d&apos;&apos;, down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.jerk.north" valueReference="18" description="eta_d&apos;&apos;&apos;, north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s3"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.jerk.east" valueReference="19" description="eta_d&apos;&apos;&apos;, east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s3"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory.jerk.down" valueReference="20" description="eta_d&apos;&apos;&apos;, down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s3"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
