<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="srths.Controller" guid="{a6bc36c9-9a38-3791-1a8d-ac0bfae1c62c}" description="Tracking controller of srths: model predictive control (active-set QP, clarabel fallback) with a Kalman filter and quartic reference extrapolation" author="srths developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="srths-fmi 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="srths_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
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
  <DefaultExperiment startTime="0.0" stepSize="0.000244140625"/>
  <ModelVariables>
    <ScalarVariable name="control_interval" valueReference="0" description="Control interval: a new command every interval, held in between, s (paper: 1/1024 s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-5" max="1.0" start="0.0009765625"/>
    </ScalarVariable>
    <ScalarVariable name="P" valueReference="1" description="Prediction horizon, number of control intervals and of future commands (paper: 10); a constrained update costs about 5 us at P = 10, 0.27 ms at 50, 2.3 ms at 100" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="100" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="output_weight" valueReference="2" description="Output weight w on the tracking error in mm, 1/mm (paper: 64.072)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000000.0" start="64.072"/>
    </ScalarVariable>
    <ScalarVariable name="move_weight" valueReference="3" description="Move-suppression weight on the command increments in mm, 1/mm^2 (decision: 0.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000000.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="stroke_limit" valueReference="4" description="Limit on the predicted actuator displacement |x_m|, m (paper: 250 mm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-6" max="10.0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_limit" valueReference="5" description="Limit on the predicted actuator velocity |x_m&apos;|, m/s (paper: 100 mm/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1e-6" max="100.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="Td" valueReference="6" description="Extrapolation delay Td of the quartic reference extrapolation, a multiple of the control interval, s (decision: 3 control intervals)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-5" max="1000.0" start="0.0029296875"/>
    </ScalarVariable>
    <ScalarVariable name="command_delay" valueReference="7" description="Delay from a control instant to the actuator applying its command, in [0, control_interval), s (decision: one 1/4096 s step of the Jacobi loop)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1.0" start="0.000244140625"/>
    </ScalarVariable>
    <ScalarVariable name="kalman.process_noise" valueReference="8" description="Kalman filter: variance of a white disturbance on the command per control interval, m^2 (decision)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="1e-20" max="1.0" start="1e-8"/>
    </ScalarVariable>
    <ScalarVariable name="kalman.measurement_noise" valueReference="9" description="Kalman filter: variance of the displacement measurement, m^2 (decision)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="1e-20" max="1.0" start="1e-12"/>
    </ScalarVariable>
    <ScalarVariable name="kalman.disturbance_noise" valueReference="10" description="Kalman filter: variance of the per-interval increment of the output disturbance, m^2 (decision)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="1e-20" max="1.0" start="1e-12"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.b0" valueReference="11" description="Prediction model G(s) = b0/(s^2 + a1 s + a0): b0, 1/s^2 (default: the damper FMU&apos;s actuator)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.001" max="100000000.0" start="3060.0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.a1" valueReference="12" description="Prediction model G(s): a1, 1/s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="10000.0" start="267.0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.a0" valueReference="13" description="Prediction model G(s): a0, 1/s^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.001" max="100000000.0" start="3060.0"/>
    </ScalarVariable>
    <ScalarVariable name="x_ref" valueReference="14" description="Target displacement (the structure&apos;s first floor), m" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="x_meas" valueReference="15" description="Measured actuator displacement, m" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="16" description="Actuator command, m, held between control instants" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="r_hat" valueReference="17" description="Extrapolated reference used by the last control update, m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="x_hat" valueReference="18" description="Kalman estimate of the actuator displacement, m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="solver_failures" valueReference="19" description="Number of control updates where neither the active-set method nor its fallback clarabel solved the QP (a safe command was applied and a warning logged)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="constraint_active" valueReference="20" description="The last control update had an active stroke or velocity constraint (solved by the active-set method, clarabel its fallback)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="clarabel_solves" valueReference="21" description="Number of control updates that needed the constrained QP (active-set method, clarabel its fallback; the name is from before the active-set method); the rest used the unconstrained closed form" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
