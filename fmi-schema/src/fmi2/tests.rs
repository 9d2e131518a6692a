//! Unit tests of modelDescription.xml parsing on handwritten fixtures.

use std::collections::HashMap;

use super::*;

/// A description using every element kind the importer reads (plus some it must ignore).
const FULL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="demo.Model" guid="{abc-123}"
    description="fixture" generationTool="hand" variableNamingConvention="structured"
    numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="demo_me"/>
  <CoSimulation modelIdentifier="demo" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="1" canSerializeFMUstate="false" maxOutputDerivativeOrder="2">
    <SourceFiles><File name="demo.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="mm"><BaseUnit m="1" factor="0.001"/><DisplayUnit name="cm" factor="0.1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="degC"><BaseUnit K="1" offset="273.15"/></Unit>
    <Unit name="1"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Force"><Real quantity="Force" unit="N"/></SimpleType>
    <SimpleType name="Mode">
      <Enumeration><Item name="off" value="1"/><Item name="on" value="2"/></Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories><Category name="logAll"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="10.5" tolerance="1e-6" stepSize="0.000244140625"/>
  <VendorAnnotations><Tool name="x"><anything/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="x[1]" valueReference="7" causality="output" variability="continuous"
        initial="calculated" description="first floor">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="a_g" valueReference="3" causality="input">
      <Real start="0.0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="f" valueReference="4" causality="input">
      <Real declaredType="Force" start="-1.5E3"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="5" causality="parameter" variability="fixed"
        initial="exact">
      <Real start="INF"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[1])" valueReference="8">
      <Real derivative="1"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="7" causality="parameter" variability="fixed">
      <Integer start="-42"/>
    </ScalarVariable>
    <ScalarVariable name="noise_on" valueReference="7" causality="parameter" variability="tunable">
      <Boolean start="true"/>
      <Annotations><Tool name="y"/></Annotations>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="1" causality="parameter" variability="fixed">
      <String start="a &amp; b"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="2" causality="parameter" variability="discrete"
        initial="approx">
      <Enumeration declaredType="Mode" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="time" valueReference="0" causality="independent">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies="2 3" dependenciesKind="dependent fixed"/></Outputs>
    <Derivatives><Unknown index="5"/></Derivatives>
    <InitialUnknowns><Unknown index="1" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

fn parse(xml: &str) -> Result<ModelDescription, Error> {
    ModelDescription::parse(xml, "fixture.fmu")
}

fn error_text(xml: &str) -> String {
    match parse(xml) {
        Ok(_) => panic!("the fixture was accepted"),
        Err(e) => e.to_string(),
    }
}

/// FULL with one substring replaced (the replaced text must occur).
fn full_with(from: &str, to: &str) -> String {
    assert!(FULL.contains(from), "fixture lacks {from}");
    FULL.replacen(from, to, 1)
}

#[test]
fn header_attributes_and_co_simulation_flags() {
    let md = parse(FULL).unwrap();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "demo.Model");
    assert_eq!(md.guid, "{abc-123}");
    assert_eq!(md.description.as_deref(), Some("fixture"));
    assert_eq!(md.generation_tool.as_deref(), Some("hand"));
    assert_eq!(md.variable_naming_convention, NamingConvention::Structured);
    assert_eq!(md.model_identifier(), "demo");
    let cs = &md.co_simulation;
    assert!(cs.capabilities.can_handle_variable_communication_step_size);
    assert!(
        cs.capabilities.can_get_and_set_fmu_state,
        "\"1\" is a true xs:boolean"
    );
    assert!(!cs.capabilities.can_serialize_fmu_state);
    assert!(
        !cs.capabilities.can_interpolate_inputs,
        "absent flags are false"
    );
    assert!(!cs.capabilities.can_be_instantiated_only_once_per_process);
    assert_eq!(cs.capabilities.max_output_derivative_order, 2);
}

#[test]
fn unit_definitions_and_default_experiment() {
    let md = parse(FULL).unwrap();
    let names: Vec<&str> = md
        .unit_definitions
        .iter()
        .map(|u| u.name.as_str())
        .collect();
    assert_eq!(names, ["m", "mm", "N", "degC", "1"]);
    let mm = md.unit_definitions[1].base_unit.as_ref().unwrap();
    assert_eq!((mm.m, mm.kg, mm.factor, mm.offset), (1, 0, 0.001, 0.0));
    let newton = md.unit_definitions[2].base_unit.as_ref().unwrap();
    assert_eq!(
        (newton.kg, newton.m, newton.s, newton.factor),
        (1, 1, -2, 1.0)
    );
    assert_eq!(
        md.unit_definitions[3].base_unit.as_ref().unwrap().offset,
        273.15
    );
    assert_eq!(md.unit_definitions[4].base_unit, None);
    let de = md.default_experiment.unwrap();
    assert_eq!(de.start_time, Some(0.0));
    assert_eq!(de.stop_time, Some(10.5));
    assert_eq!(de.tolerance, Some(1e-6));
    assert_eq!(de.step_size, Some(1.0 / 4096.0));
}

#[test]
fn scalar_variables_of_every_type() {
    let md = parse(FULL).unwrap();
    assert_eq!(md.variables.len(), 10);

    let x1 = md.variable("x[1]").unwrap();
    assert_eq!(x1.value_reference, 7);
    assert_eq!(x1.causality, Causality::Output);
    assert_eq!(x1.variability, Variability::Continuous);
    assert_eq!(x1.initial, Some(Initial::Calculated));
    assert_eq!(x1.description.as_deref(), Some("first floor"));
    assert_eq!(x1.unit(), Some("m"));
    assert_eq!(x1.real_start(), None);

    let a_g = md.variable("a_g").unwrap();
    assert_eq!(a_g.causality, Causality::Input);
    assert_eq!(a_g.real_start(), Some(0.0));
    assert_eq!(a_g.unit(), Some("m/s2"));

    let f = md.variable("f").unwrap();
    assert_eq!(f.real_start(), Some(-1500.0));
    assert_eq!(f.real_range(), (None, None), "no min or max anywhere");
    assert_eq!(
        f.unit(),
        Some("N"),
        "unit inherited from declaredType Force"
    );

    let m = md.variable("m").unwrap();
    assert_eq!(m.causality, Causality::Parameter);
    assert_eq!(m.variability, Variability::Fixed);
    assert_eq!(m.initial, Some(Initial::Exact));
    assert_eq!(m.real_start(), Some(f64::INFINITY));

    let der = md.variable("der(x[1])").unwrap();
    assert_eq!(der.causality, Causality::Local, "default causality");
    assert!(matches!(
        der.variable_type,
        VariableType::Real {
            derivative: Some(1),
            ..
        }
    ));

    assert_eq!(
        md.variable("seed").unwrap().variable_type,
        VariableType::Integer {
            start: Some(-42),
            min: None,
            max: None,
            declared_type: None
        }
    );
    let noise_on = md.variable("noise_on").unwrap();
    assert_eq!(noise_on.variability, Variability::Tunable);
    assert_eq!(
        noise_on.variable_type,
        VariableType::Boolean {
            start: Some(true),
            declared_type: None
        }
    );
    assert_eq!(
        md.variable("label").unwrap().variable_type,
        VariableType::String {
            start: Some("a & b".to_owned()),
            declared_type: None
        }
    );
    let mode = md.variable("mode").unwrap();
    assert_eq!(mode.variability, Variability::Discrete);
    assert_eq!(mode.initial, Some(Initial::Approx));
    assert_eq!(
        mode.variable_type,
        VariableType::Enumeration {
            start: Some(2),
            declared_type: "Mode".to_owned()
        }
    );
    assert_eq!(
        md.variable("time").unwrap().causality,
        Causality::Independent
    );
}

#[test]
fn typed_references_resolve_by_name_and_check_the_type() {
    let md = parse(FULL).unwrap();
    assert_eq!(md.real_ref("a_g").unwrap(), 3);
    assert_eq!(md.real_ref("x[1]").unwrap(), 7);
    // The same value reference 7 is a different variable in each base type.
    assert_eq!(md.integer_ref("seed").unwrap(), 7);
    assert_eq!(md.boolean_ref("noise_on").unwrap(), 7);
    assert_eq!(md.string_ref("label").unwrap(), 1);
    assert_eq!(md.enumeration_ref("mode").unwrap(), 2);

    let wrong = md.real_ref("seed").unwrap_err().to_string();
    assert_eq!(
        wrong,
        "FMU fixture.fmu: variable \"seed\" is of type Integer, not Real"
    );
    let missing = md.boolean_ref("x[4]").unwrap_err().to_string();
    assert_eq!(missing, "FMU fixture.fmu: no variable named \"x[4]\"");
    assert!(
        md.integer_ref("mode").is_err(),
        "Enumeration is not Integer"
    );
}

#[test]
fn model_structure_indices_become_zero_based() {
    let md = parse(FULL).unwrap();
    let s = &md.model_structure;
    assert_eq!(
        s.outputs,
        vec![Unknown {
            variable: 0,
            dependencies: Some(vec![1, 2])
        }]
    );
    assert_eq!(
        s.derivatives,
        vec![Unknown {
            variable: 4,
            dependencies: None
        }]
    );
    assert_eq!(s.initial_unknowns[0].dependencies, Some(vec![]));
}

#[test]
fn a_minimal_description_gets_the_standard_defaults() {
    let md = parse(
        r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
             <CoSimulation modelIdentifier="m"/>
           </fmiModelDescription>"#,
    )
    .unwrap();
    assert_eq!(md.variable_naming_convention, NamingConvention::Flat);
    assert!(md.variables.is_empty());
    assert!(md.unit_definitions.is_empty());
    assert_eq!(md.default_experiment, None);
    assert_eq!(md.model_structure, ModelStructure::default());
    let one = parse(
        r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
             <CoSimulation modelIdentifier="m"/>
             <ModelVariables><ScalarVariable name="v" valueReference="0"><Real/></ScalarVariable></ModelVariables>
           </fmiModelDescription>"#,
    )
    .unwrap();
    let v = one.variable("v").unwrap();
    assert_eq!(
        (v.causality, v.variability, v.initial),
        (Causality::Local, Variability::Continuous, None)
    );
}

#[test]
fn other_fmi_versions_are_rejected_by_name() {
    let fmi3 = full_with(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
    assert_eq!(
        error_text(&fmi3),
        "FMU fixture.fmu: fmiVersion is \"3.0\"; this importer supports FMI 2.0 only"
    );
    let fmi1 = full_with(r#"fmiVersion="2.0""#, r#"fmiVersion="1.0""#);
    assert!(error_text(&fmi1).contains("fmiVersion is \"1.0\""));
    let none = full_with(r#"fmiVersion="2.0""#, "");
    assert_eq!(
        error_text(&none),
        "FMU fixture.fmu: modelDescription.xml: attribute fmiVersion is missing"
    );
}

#[test]
fn a_model_exchange_only_fmu_is_rejected() {
    let start = FULL.find("<CoSimulation").unwrap();
    let end = FULL.find("</CoSimulation>").unwrap() + "</CoSimulation>".len();
    let me_only = format!("{}{}", &FULL[..start], &FULL[end..]);
    assert_eq!(
        error_text(&me_only),
        "FMU fixture.fmu: modelDescription.xml has no <CoSimulation> element; this importer \
         supports FMI 2.0 Co-Simulation FMUs only"
    );
}

#[test]
fn malformed_documents_give_errors_naming_what_is_wrong() {
    let cases = [
        (
            full_with(r#"guid="{abc-123}""#, ""),
            "attribute guid is missing",
        ),
        (
            full_with(r#"modelIdentifier="demo""#, r#"modelIdentifier="../evil""#),
            "modelIdentifier \"../evil\" is not a valid file stem",
        ),
        (
            full_with(r#"valueReference="3""#, r#"valueReference="-3""#),
            "attribute valueReference of variable \"a_g\" = \"-3\" is not an unsigned 32-bit integer",
        ),
        (
            full_with(r#"name="a_g" valueReference="3""#, r#"name="a_g""#),
            "attribute valueReference of variable \"a_g\" is missing",
        ),
        (
            full_with(r#"start="-1.5E3""#, r#"start="heavy""#),
            "Real start of variable \"f\" = \"heavy\" is not a real number",
        ),
        (
            full_with(r#"<Boolean start="true"/>"#, r#"<Boolean start="yes"/>"#),
            "Boolean start of variable \"noise_on\" = \"yes\" is not a boolean",
        ),
        (
            full_with(r#"causality="input""#, r#"causality="inlet""#),
            "attribute causality of variable \"a_g\" = \"inlet\" is unknown",
        ),
        (
            full_with(r#"<Real start="0.0" unit="m/s2"/>"#, ""),
            "variable \"a_g\" has no Real, Integer, Boolean, String or Enumeration element",
        ),
        (
            full_with(
                r#"<Integer start="-42"/>"#,
                r#"<Integer start="-42"/><Real/>"#,
            ),
            "variable \"seed\" has both a Real and a Integer element",
        ),
        (
            full_with(r#"name="label""#, r#"name="a_g""#),
            "two ScalarVariables are named \"a_g\"",
        ),
        (
            full_with(
                r#"<Derivatives><Unknown index="5"/>"#,
                r#"<Derivatives><Unknown index="11"/>"#,
            ),
            "ModelStructure/Derivatives: index \"11\" is not between 1 and 10",
        ),
        (
            full_with(
                r#"variableNamingConvention="structured""#,
                r#"variableNamingConvention="tree""#,
            ),
            "variableNamingConvention = \"tree\" is neither",
        ),
        (
            "<notXml".to_owned(),
            "not a valid fmiModelDescription document",
        ),
    ];
    for (xml, expected) in cases {
        let text = error_text(&xml);
        assert!(
            text.starts_with("FMU fixture.fmu: modelDescription.xml: "),
            "{text}"
        );
        assert!(
            text.contains(expected),
            "expected \"{expected}\" in \"{text}\""
        );
    }
}

/// Variables with min and max of their own, from their declaredType, or both.
const RANGES: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="ranges" guid="g">
  <CoSimulation modelIdentifier="ranges"/>
  <TypeDefinitions>
    <SimpleType name="Voltage"><Real quantity="Voltage" unit="V" min="0.0" max="10"/></SimpleType>
    <SimpleType name="Count"><Integer min="1" max="200"/></SimpleType>
    <SimpleType name="Mode">
      <Enumeration><Item name="off" value="1"/><Item name="on" value="2"/></Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="gain" valueReference="0"><Real min="-1.5" max="2.5e3" start="1"/></ScalarVariable>
    <ScalarVariable name="lower_only" valueReference="1"><Real min="0" start="0"/></ScalarVariable>
    <ScalarVariable name="free" valueReference="2"><Real start="INF"/></ScalarVariable>
    <ScalarVariable name="v_in" valueReference="3"><Real declaredType="Voltage" start="5"/></ScalarVariable>
    <ScalarVariable name="v_low" valueReference="4"><Real declaredType="Voltage" max="3" start="3"/></ScalarVariable>
    <ScalarVariable name="v_neg" valueReference="5"><Real declaredType="Voltage" unit="mV" min="-5"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0"><Integer min="-3" max="3" start="0"/></ScalarVariable>
    <ScalarVariable name="horizon" valueReference="1"><Integer declaredType="Count" start="10"/></ScalarVariable>
    <ScalarVariable name="short" valueReference="2"><Integer declaredType="Count" max="20" start="20"/></ScalarVariable>
    <ScalarVariable name="wide" valueReference="3"><Integer declaredType="Count" min="-2147483648" max="2147483647"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="4"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
"#;

/// RANGES with one substring replaced (the replaced text must occur).
fn ranges_with(from: &str, to: &str) -> String {
    assert!(RANGES.contains(from), "fixture lacks {from}");
    RANGES.replacen(from, to, 1)
}

#[test]
fn min_and_max_are_read_from_the_variable_element() {
    let md = parse(RANGES).unwrap();
    let gain = md.variable("gain").unwrap();
    assert_eq!(
        gain.variable_type,
        VariableType::Real {
            start: Some(1.0),
            unit: None,
            min: Some(-1.5),
            max: Some(2500.0),
            declared_type: None,
            derivative: None
        }
    );
    assert_eq!(gain.real_range(), (Some(-1.5), Some(2500.0)));
    assert_eq!(gain.integer_range(), (None, None), "not an Integer");
    assert_eq!(
        md.variable("lower_only").unwrap().real_range(),
        (Some(0.0), None),
        "a start equal to min is within the range"
    );
    assert_eq!(
        md.variable("free").unwrap().real_range(),
        (None, None),
        "no bound: any start, even INF"
    );
    let n = md.variable("n").unwrap();
    assert_eq!(
        n.variable_type,
        VariableType::Integer {
            start: Some(0),
            min: Some(-3),
            max: Some(3),
            declared_type: None
        }
    );
    assert_eq!(n.integer_range(), (Some(-3), Some(3)));
    assert_eq!(n.real_range(), (None, None), "not a Real");
}

#[test]
fn min_and_max_fall_back_to_the_declared_type() {
    let md = parse(RANGES).unwrap();
    let v_in = md.variable("v_in").unwrap();
    assert_eq!(v_in.real_range(), (Some(0.0), Some(10.0)));
    assert_eq!(v_in.unit(), Some("V"));
    assert_eq!(
        md.variable("horizon").unwrap().integer_range(),
        (Some(1), Some(200))
    );
    // The reader resolves no declared type of an Enumeration: its variant has no min or max.
    assert_eq!(
        md.variable("mode").unwrap().variable_type,
        VariableType::Enumeration {
            start: Some(1),
            declared_type: "Mode".to_owned()
        }
    );
}

#[test]
fn the_variable_element_overrides_the_declared_type_attribute_by_attribute() {
    let md = parse(RANGES).unwrap();
    let v_low = md.variable("v_low").unwrap();
    assert_eq!(
        v_low.real_range(),
        (Some(0.0), Some(3.0)),
        "own max, declared min"
    );
    assert_eq!(v_low.unit(), Some("V"));
    let v_neg = md.variable("v_neg").unwrap();
    assert_eq!(
        v_neg.real_range(),
        (Some(-5.0), Some(10.0)),
        "own min, declared max"
    );
    assert_eq!(v_neg.unit(), Some("mV"));
    assert_eq!(
        md.variable("short").unwrap().integer_range(),
        (Some(1), Some(20))
    );
    assert_eq!(
        md.variable("wide").unwrap().integer_range(),
        (Some(i32::MIN), Some(i32::MAX)),
        "both overridden, the whole 32-bit range"
    );
}

/// Each case must be refused with exactly this message after the common prefix.
fn assert_refused(cases: &[(String, &str)]) {
    for (xml, expected) in cases {
        let text = error_text(xml);
        assert_eq!(
            text,
            format!("FMU fixture.fmu: modelDescription.xml: {expected}")
        );
    }
}

#[test]
fn min_greater_than_max_is_refused() {
    assert_refused(&[
        (
            ranges_with(r#"min="-1.5" max="2.5e3" start="1""#, r#"min="3" max="1""#),
            "Real min 3.0 of variable \"gain\" is greater than its max 1.0",
        ),
        (
            ranges_with(r#"min="-3" max="3" start="0""#, r#"min="4" max="3""#),
            "Integer min 4 of variable \"n\" is greater than its max 3",
        ),
        (
            ranges_with(r#"max="3" start="3""#, r#"max="-1""#),
            "Real min 0.0 (from declaredType \"Voltage\") of variable \"v_low\" is greater than \
             its max -1.0",
        ),
        (
            ranges_with(r#"max="20" start="20""#, r#"max="0""#),
            "Integer min 1 (from declaredType \"Count\") of variable \"short\" is greater than \
             its max 0",
        ),
        (
            ranges_with(r#"min="0.0" max="10""#, r#"min="10" max="0.0""#),
            "Real min 10.0 of SimpleType \"Voltage\" is greater than its max 0.0",
        ),
        (
            ranges_with(
                r#"<Integer min="1" max="200"/>"#,
                r#"<Integer min="2" max="1"/>"#,
            ),
            "Integer min 2 of SimpleType \"Count\" is greater than its max 1",
        ),
    ]);
    // min == max is a valid (single-value) range.
    let md = parse(&ranges_with(
        r#"min="-1.5" max="2.5e3" start="1""#,
        r#"min="1" max="1" start="1""#,
    ))
    .unwrap();
    assert_eq!(
        md.variable("gain").unwrap().real_range(),
        (Some(1.0), Some(1.0))
    );
}

#[test]
fn a_start_value_outside_the_range_is_refused() {
    assert_refused(&[
        (
            ranges_with(r#"max="2.5e3" start="1""#, r#"max="2.5e3" start="2500.5""#),
            "Real start 2500.5 of variable \"gain\" is greater than its max 2500.0",
        ),
        (
            ranges_with(r#"max="2.5e3" start="1""#, r#"max="2.5e3" start="-2""#),
            "Real start -2.0 of variable \"gain\" is less than its min -1.5",
        ),
        (
            ranges_with(
                r#"<Real min="0" start="0"/>"#,
                r#"<Real min="0" start="-1e-300"/>"#,
            ),
            "Real start -1e-300 of variable \"lower_only\" is less than its min 0.0",
        ),
        (
            ranges_with(
                r#"<Real min="0" start="0"/>"#,
                r#"<Real min="0" start="-INF"/>"#,
            ),
            "Real start -inf of variable \"lower_only\" is less than its min 0.0",
        ),
        (
            ranges_with(
                r#"<Real min="0" start="0"/>"#,
                r#"<Real min="0" start="NaN"/>"#,
            ),
            "Real start NaN of variable \"lower_only\" is less than its min 0.0",
        ),
        (
            ranges_with(
                r#"declaredType="Voltage" start="5""#,
                r#"declaredType="Voltage" start="-1""#,
            ),
            "Real start -1.0 of variable \"v_in\" is less than its min 0.0 (from declaredType \
             \"Voltage\")",
        ),
        (
            ranges_with(
                r#"declaredType="Voltage" start="5""#,
                r#"declaredType="Voltage" start="11""#,
            ),
            "Real start 11.0 of variable \"v_in\" is greater than its max 10.0 (from declaredType \
             \"Voltage\")",
        ),
        (
            ranges_with(r#"max="3" start="3""#, r#"max="3" start="4""#),
            "Real start 4.0 of variable \"v_low\" is greater than its max 3.0",
        ),
        (
            ranges_with(r#"max="3" start="0""#, r#"max="3" start="-4""#),
            "Integer start -4 of variable \"n\" is less than its min -3",
        ),
        (
            ranges_with(
                r#"declaredType="Count" start="10""#,
                r#"declaredType="Count" start="0""#,
            ),
            "Integer start 0 of variable \"horizon\" is less than its min 1 (from declaredType \
             \"Count\")",
        ),
        (
            ranges_with(r#"max="20" start="20""#, r#"max="20" start="21""#),
            "Integer start 21 of variable \"short\" is greater than its max 20",
        ),
    ]);
}

#[test]
fn a_min_or_max_that_is_not_a_finite_number_is_refused() {
    assert_refused(&[
        (
            ranges_with(r#"min="-1.5""#, r#"min="low""#),
            "Real min of variable \"gain\" = \"low\" is not a real number",
        ),
        (
            ranges_with(r#"max="2.5e3""#, r#"max="""#),
            "Real max of variable \"gain\" = \"\" is not a real number",
        ),
        (
            ranges_with(r#"max="2.5e3""#, r#"max="INF""#),
            "Real max of variable \"gain\" = \"INF\" is not a finite real number",
        ),
        (
            ranges_with(r#"min="-1.5""#, r#"min="-INF""#),
            "Real min of variable \"gain\" = \"-INF\" is not a finite real number",
        ),
        (
            ranges_with(r#"min="-1.5""#, r#"min="NaN""#),
            "Real min of variable \"gain\" = \"NaN\" is not a finite real number",
        ),
        (
            ranges_with(r#"min="-1.5""#, r#"min="1e999""#),
            "Real min of variable \"gain\" = \"1e999\" is not a finite real number",
        ),
        (
            ranges_with(r#"min="-3""#, r#"min="-3.0""#),
            "Integer min of variable \"n\" = \"-3.0\" is not a 32-bit integer",
        ),
        (
            ranges_with(r#"max="2147483647""#, r#"max="2147483648""#),
            "Integer max of variable \"wide\" = \"2147483648\" is not a 32-bit integer",
        ),
        (
            ranges_with(r#"min="0.0" max="10""#, r#"min="zero" max="10""#),
            "Real min of SimpleType \"Voltage\" = \"zero\" is not a real number",
        ),
        (
            ranges_with(r#"min="0.0" max="10""#, r#"min="0.0" max="INF""#),
            "Real max of SimpleType \"Voltage\" = \"INF\" is not a finite real number",
        ),
        (
            ranges_with(
                r#"<Integer min="1" max="200"/>"#,
                r#"<Integer min="one" max="200"/>"#,
            ),
            "Integer min of SimpleType \"Count\" = \"one\" is not a 32-bit integer",
        ),
    ]);
}

#[test]
fn the_committed_model_descriptions_parse_with_their_ranges() {
    let descriptions = [
        (
            "srths_structure",
            include_str!("../../../modelDescription/srths_structure/modelDescription.xml"),
        ),
        (
            "srths_damper",
            include_str!("../../../modelDescription/srths_damper/modelDescription.xml"),
        ),
        (
            "srths_controller",
            include_str!("../../../modelDescription/srths_controller/modelDescription.xml"),
        ),
    ];
    let mut parsed = HashMap::new();
    for (name, xml) in descriptions {
        let md = ModelDescription::parse(xml, name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(md.model_identifier(), name);
        parsed.insert(name, md);
    }

    let damper = &parsed["srths_damper"];
    for name in ["k_xa", "k_xb", "k_wa", "k_wb", "rho"] {
        assert_eq!(
            damper.variable(name).unwrap().real_range(),
            (Some(0.0), Some(1e7)),
            "damper {name} has min=\"0.0\" max=\"10000000.0\""
        );
    }
    for name in ["V_min", "V_max"] {
        assert_eq!(
            damper.variable(name).unwrap().real_range(),
            (Some(0.0), Some(100.0))
        );
    }
    assert_eq!(
        damper.variable("sigma_f").unwrap().real_range(),
        (Some(0.0), Some(1e6))
    );
    assert_eq!(damper.variable("V_max").unwrap().real_start(), Some(2.25));
    assert_eq!(
        damper.variable("noise_seed").unwrap().integer_range(),
        (Some(0), None)
    );
    assert_eq!(
        damper.variable("actuator.b0").unwrap().real_range(),
        (Some(1e-3), Some(1e8))
    );

    let controller = &parsed["srths_controller"];
    assert_eq!(
        controller.variable("P").unwrap().variable_type,
        VariableType::Integer {
            start: Some(10),
            min: Some(1),
            max: Some(100),
            declared_type: None
        }
    );
    assert_eq!(
        controller.variable("command_delay").unwrap().real_range(),
        (Some(0.0), Some(1.0))
    );
    assert_eq!(
        controller
            .variable("control_interval")
            .unwrap()
            .real_range(),
        (Some(1e-5), Some(1.0))
    );

    // The structure declares a physical range for each parameter and none for its inputs and
    // outputs.
    let structure = &parsed["srths_structure"];
    assert_eq!(
        structure.variable("m").unwrap().real_range(),
        (Some(1.0), Some(1e8))
    );
    assert_eq!(
        structure.variable("L_c").unwrap().real_range(),
        (Some(0.05), Some(50.0))
    );
    for v in &structure.variables {
        if v.name.contains('[') || v.name == "a_g" || v.name == "f" {
            assert_eq!(v.real_range(), (None, None), "{}", v.name);
        }
        assert_eq!(v.integer_range(), (None, None), "{}", v.name);
    }
}

/// A description that meets the exporter rules of `check_fmi_rules`.
const STRICT: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="p" valueReference="0" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="4" dependencies="2"/></Outputs>
    <InitialUnknowns><Unknown index="4"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn the_exporter_rules_name_the_variable_or_the_list_at_fault() {
    parse(STRICT).unwrap().check_fmi_rules().unwrap();
    let cases = [
        (
            (
                r#"valueReference="1" causality="input">"#,
                r#"valueReference="0" causality="input">"#,
            ),
            "variable 2 (u): value reference used twice for one type",
        ),
        (
            (r#"<Real start="1"/>"#, "<Real/>"),
            "variable 1 (p): causality/variability/initial/start not allowed by FMI 2.0",
        ),
        (
            (r#"variability="discrete""#, r#"variability="continuous""#),
            "variable 3 (n): only Real variables can be continuous",
        ),
        (
            (r#"dependencies="2""#, r#"dependencies="1""#),
            "output 4 depends on 1, not an input",
        ),
        (
            (
                r#"<Outputs><Unknown index="4" dependencies="2"/></Outputs>"#,
                "",
            ),
            "ModelStructure/Outputs lists [], the outputs are [4]",
        ),
        (
            (
                r#"<InitialUnknowns><Unknown index="4"/></InitialUnknowns>"#,
                "<InitialUnknowns/>",
            ),
            "ModelStructure/InitialUnknowns lists [], expected [4]",
        ),
    ];
    for ((from, to), expected) in cases {
        assert!(STRICT.contains(from), "fixture lacks {from}");
        let md = parse(&STRICT.replacen(from, to, 1)).unwrap();
        assert_eq!(
            md.check_fmi_rules().unwrap_err().to_string(),
            format!("FMU fixture.fmu: modelDescription.xml: {expected}")
        );
    }
}

#[test]
fn a_document_read_is_written_back_with_its_values_as_written() {
    let doc = xml::FmiModelDescription::from_xml(FULL, "fixture.fmu").unwrap();
    let again = xml::FmiModelDescription::from_xml(&doc.to_xml(), "fixture.fmu").unwrap();
    assert_eq!(again, doc);
    // A bad value survives a round trip, for the validation pass to report.
    let bad = full_with(r#"start="-1.5E3""#, r#"start="heavy""#);
    let doc = xml::FmiModelDescription::from_xml(&bad, "fixture.fmu").unwrap();
    assert!(doc.to_xml().contains(r#"start="heavy""#));
    assert_eq!(
        parse(&bad).unwrap_err(),
        doc.validate("fixture.fmu").unwrap_err()
    );
}
