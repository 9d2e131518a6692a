<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="srths.Damper" guid="{aab8317b-f147-c0f8-91f6-51d3ffe572ea}" description="Virtual physical substructure of srths: servo-hydraulic actuator in series with a viscous + Dahl MR damper, bang-bang voltage, noisy load cell" author="srths developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="srths-fmi 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="srths_damper" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.s/(m.V)">
      <BaseUnit m="-2" s="2" A="1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/V">
      <BaseUnit m="-1" s="1" A="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
    <ScalarVariable name="actuator.b0" valueReference="0" description="Actuator G(s) = b0/(s^2 + a1 s + a0): numerator gain b0, 1/s^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.001" max="100000000.0" start="3060.0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.a1" valueReference="1" description="Actuator G(s): coefficient a1, 1/s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="10000.0" start="267.0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.a0" valueReference="2" description="Actuator G(s): coefficient a0, 1/s^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.001" max="100000000.0" start="3060.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_xa" valueReference="3" description="MR damper viscous coefficient, passive part, N s/m (paper: 9.78 N s/cm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" max="10000000.0" start="977.9999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="k_xb" valueReference="4" description="MR damper viscous coefficient per volt, N s/(m V) (paper: 40.75 N s/(cm V))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/(m.V)" min="0.0" max="10000000.0" start="4075.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_wa" valueReference="5" description="MR damper Dahl (dry-friction) force, passive part, N" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" max="10000000.0" start="60.11"/>
    </ScalarVariable>
    <ScalarVariable name="k_wb" valueReference="6" description="MR damper Dahl force per volt, N/V" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/V" min="0.0" max="10000000.0" start="344.78"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="7" description="Dahl model shape parameter, 1/m (paper: 47.95 1/cm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0.0" max="10000000.0" start="4795.0"/>
    </ScalarVariable>
    <ScalarVariable name="V_min" valueReference="8" description="Bang-bang low voltage, V (decision: 0 V; the paper gives no range)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="V_max" valueReference="9" description="Bang-bang high voltage, V (decision: 2.25 V; the paper gives no range)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.0" max="100.0" start="2.25"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_f" valueReference="10" description="Load-cell noise standard deviation, N (decision: 2.18 N, the benchmark&apos;s noise power 1.16e-3 at 4096 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" max="1000000.0" start="2.18"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="11" description="Seed of the load-cell noise generator (ChaCha8); the same seed gives the same run bit for bit" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="1940"/>
    </ScalarVariable>
    <ScalarVariable name="noise_on" valueReference="12" description="Add the load-cell noise to the measured force (draws advance either way)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="13" description="Actuator command, m, held over the step" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="x_m" valueReference="14" description="Piston (damper) displacement, m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_m" valueReference="15" description="Piston (damper) velocity from the actuator state, m/s" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="f" valueReference="16" description="Force generated by the MR damper, N" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_measured" valueReference="17" description="Force reported by the load cell: f plus noise, N" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="voltage" valueReference="18" description="Voltage applied over the last internal step by the bang-bang rule, V" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="19" description="Dahl hysteresis state w, dimensionless, |w| &lt;= 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
