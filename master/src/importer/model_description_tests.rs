//! Unit tests of modelDescription.xml parsing on handwritten fixtures.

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

fn parse(xml: &str) -> Result<ModelDescription, ImportError> {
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
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_get_and_set_fmu_state, "\"1\" is a true xs:boolean");
    assert!(!cs.can_serialize_fmu_state);
    assert!(!cs.can_interpolate_inputs, "absent flags are false");
    assert!(!cs.can_be_instantiated_only_once_per_process);
    assert_eq!(cs.max_output_derivative_order, 2);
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
