<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="srths.Structure" guid="{7b5def2c-8072-84b6-f475-037b708ad2e2}" description="Numerical substructure of srths: 3-story, 2-bay steel moment frame (benchmark frame), RK4 at 1/4096 s" author="srths developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="srths-fmi 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="srths_structure" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m4">
      <BaseUnit m="4"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events and model information (initialisation, reset, solver statistics)"/>
    <Category name="logStatusWarning" description="Calls that returned or logged a warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (a caught internal panic)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stepSize="0.000244140625"/>
  <ModelVariables>
    <ScalarVariable name="L_b" valueReference="0" description="Beam length (bay width), m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.05" max="50.0" start="0.762"/>
    </ScalarVariable>
    <ScalarVariable name="L_c" valueReference="1" description="Column length (story height), m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.05" max="50.0" start="0.635"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="2" description="Mass of each floor, kg" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1.0" max="100000000.0" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="zeta" valueReference="3" description="Modal damping ratio, the same in all three modes (classical modal damping), dimensionless" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0001" max="1.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="E" valueReference="4" description="Young&apos;s modulus of the steel, Pa" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" min="1000000.0" max="10000000000000.0" start="200000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="I_c" valueReference="5" description="Second moment of area of a column, m^4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m4" min="1e-12" max="10.0" start="1.048901e-6"/>
    </ScalarVariable>
    <ScalarVariable name="I_b" valueReference="6" description="Second moment of area of a beam, m^4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m4" min="1e-12" max="10.0" start="2.55267e-7"/>
    </ScalarVariable>
    <ScalarVariable name="a_g" valueReference="7" description="Ground acceleration, m/s^2, held over the step" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f" valueReference="8" description="Damper force between ground and floor 1, opposing floor 1&apos;s motion, N, held over the step" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="x[1]" valueReference="9" description="Floor 1 displacement relative to the ground, m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="x[2]" valueReference="10" description="Floor 2 displacement relative to the ground, m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="x[3]" valueReference="11" description="Floor 3 displacement relative to the ground, m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="12" description="Floor 1 velocity relative to the ground, m/s" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="13" description="Floor 2 velocity relative to the ground, m/s" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[3]" valueReference="14" description="Floor 3 velocity relative to the ground, m/s" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="a[1]" valueReference="15" description="Floor 1 acceleration relative to the ground, m/s^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a[2]" valueReference="16" description="Floor 2 acceleration relative to the ground, m/s^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a[3]" valueReference="17" description="Floor 3 acceleration relative to the ground, m/s^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="18" description="First natural circular frequency, rad/s" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="19" description="Second natural circular frequency, rad/s" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="20" description="Third natural circular frequency, rad/s" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies="8 9"/>
      <Unknown index="17" dependencies="8 9"/>
      <Unknown index="18" dependencies="8 9"/>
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
