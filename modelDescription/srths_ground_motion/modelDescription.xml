<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="srths.GroundMotion" guid="{90fc0dae-1ec7-d733-3e96-aa929a4a969d}" description="Ground motion of the srths hybrid model: a record (El Centro 1940 N-S by default) scaled, cut, extended by a zero tail and interpolated linearly, as a_g in m/s^2" author="srths developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="srths-fmi 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="srths_ground_motion" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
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
    <ScalarVariable name="record" valueReference="0" description="Record played: builtin:elcentro_1940_ns (El Centro 1940 N-S, in g), a file name in the FMU&apos;s resources/ folder (resources/elcentro_1940_ns.txt is the same record), or an absolute path; two-column text (time s, acceleration) or PEER NGA .AT2" causality="parameter" variability="fixed" initial="exact">
      <String start="builtin:elcentro_1940_ns"/>
    </ScalarVariable>
    <ScalarVariable name="format" valueReference="1" description="Record format: auto (.at2 is PEER NGA, anything else two-column text), text or at2" causality="parameter" variability="fixed" initial="exact">
      <String start="auto"/>
    </ScalarVariable>
    <ScalarVariable name="units" valueReference="2" description="Acceleration unit of a text record: g (9.80665 m/s^2), m/s2 or cm/s2 (AT2 files are in g)" causality="parameter" variability="fixed" initial="exact">
      <String start="g"/>
    </ScalarVariable>
    <ScalarVariable name="column" valueReference="3" description="0-based column of the acceleration in a text record (column 0 is the time, s)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2147483647" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="intensity" valueReference="4" description="Scale factor on the record, dimensionless (0.4: the benchmark&apos;s 40 %)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="tail" valueReference="5" description="Zeros after the record&apos;s last sample, s (the master&apos;s excitation.tail)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="32768.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="duration" valueReference="6" description="Use only the first seconds of the record, s; 0: the whole record (the master&apos;s excitation.duration)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="32768.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="record_end" valueReference="7" description="Time of the last record sample played, where the zero tail begins, s" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="end_time" valueReference="8" description="End of the zero tail, record_end + tail, s after the first communication point: the stop time of a run over the whole record" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="pga" valueReference="9" description="Peak ground acceleration of the played record, intensity included, m/s^2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_g" valueReference="10" description="Ground acceleration at the current communication point, m/s^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
