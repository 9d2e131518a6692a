<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="srths.examples.Lag" guid="{d78200d0-3738-5b21-e304-022c3f342312}" description="First-order lag T dy/dt + y = K u (srths-fmi example)" author="srths developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="srths-fmi 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="srths_example_lag" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events and model information (initialisation, reset, solver statistics)"/>
    <Category name="logStatusWarning" description="Calls that returned or logged a warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (a caught internal panic)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stepSize="0.015625"/>
  <ModelVariables>
    <ScalarVariable name="T" valueReference="0" description="Time constant, s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="K" valueReference="1" description="Static gain from u to y, dimensionless" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000.0" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="2" description="Output at the start time, m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_c" valueReference="3" description="Corner frequency 1/T, rad/s" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="4" description="Input, m" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="5" description="Output, m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="dy" valueReference="6" description="Rate of change of the output, m/s" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="5"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
