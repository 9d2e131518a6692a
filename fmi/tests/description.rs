//! The model description generated for the test model obeys the FMI 2.0 rules, read back with
//! the schema crate (as the importer and the ABI test host read it), and round-trips.

mod common;

use common::Lag;
use srths_abi_tests::HostLookups;
use srths_fmi::description::document;
use srths_fmi::{Model, guid, model_description};
use srths_fmi_schema::fmi2::xml::FmiModelDescription;
use srths_fmi_schema::fmi2::{BaseType, ModelDescription, VariableType};

fn parsed() -> ModelDescription {
    ModelDescription::parse(&model_description::<Lag>(), "test_lag").expect("a valid description")
}

/// Serialise, deserialise, validate: the document read back is the value the exporter built,
/// and validating either gives the same checked description.
#[test]
fn the_generated_description_round_trips_through_the_schema() {
    let built = document::<Lag>(&guid::<Lag>());
    let xml = built.to_xml();
    assert_eq!(xml, model_description::<Lag>());
    let read = FmiModelDescription::from_xml(&xml, "test_lag").unwrap();
    assert_eq!(read, built);
    let checked = read.validate("test_lag").unwrap();
    assert_eq!(checked, built.validate("test_lag").unwrap());
    assert_eq!(
        read.to_xml(),
        xml,
        "writing what was read gives the same bytes"
    );
    checked.check_fmi_rules().unwrap();
}

#[test]
fn the_generated_description_obeys_fmi_rules() {
    let md = parsed();
    md.check_fmi_rules().unwrap();
    assert_eq!(md.guid, guid::<Lag>());
    assert_eq!(md.model_identifier(), "test_lag");
    assert_eq!(md.default_step(), Some(0.0078125));
    let categories: Vec<&str> = md.log_categories.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        categories,
        [
            "logEvents",
            "logStatusWarning",
            "logStatusError",
            "logStatusFatal"
        ]
    );
    // Index order = variable-table order = value references.
    assert_eq!(md.variables.len(), Lag::VARIABLES.len());
    for (x, v) in md.variables.iter().zip(Lag::VARIABLES) {
        assert_eq!((x.name.as_str(), x.value_reference), (v.name, v.vr));
        assert_eq!(x.variable_type.name(), v.type_name());
    }
    // Every output listed, with its direct feedthrough: err (index 12) on u (index 7).
    let outputs: Vec<(usize, Option<Vec<usize>>)> = md
        .model_structure
        .outputs
        .iter()
        .map(|u| {
            let one_based = |i: &usize| i + 1;
            (
                u.variable + 1,
                u.dependencies
                    .as_ref()
                    .map(|d| d.iter().map(one_based).collect()),
            )
        })
        .collect();
    assert_eq!(
        outputs,
        [
            (11, Some(vec![])),
            (12, Some(vec![7])),
            (13, Some(vec![])),
            (14, Some(vec![])),
            (15, Some(vec![]))
        ]
    );
    let initial: Vec<usize> = md
        .model_structure
        .initial_unknowns
        .iter()
        .map(|u| u.variable + 1)
        .collect();
    assert_eq!(initial, [6, 11, 12, 13, 14, 15]);
    // Start values of every type and attribute escaping survive the XML.
    assert!(matches!(
        &md.var("label").variable_type,
        VariableType::String { start: Some(s), .. } if s == "lag"
    ));
    assert!(matches!(
        md.var("frozen").variable_type,
        VariableType::Boolean {
            start: Some(false),
            ..
        }
    ));
    assert_eq!(md.var("count_start").integer_range(), (Some(0), Some(1000)));
    assert_eq!(md.var("tau").real_start(), Some(0.1));
    assert_eq!(md.var("tau").unit(), Some("s"));
    assert_eq!(md.var("tag").variable_type.base_type(), BaseType::String);
    assert_eq!(md.var("k").real_range(), (Some(-10.0), Some(10.0)));
    let xml = model_description::<Lag>();
    assert!(xml.contains(r#"<Integer min="0" max="1000" start="#));
    assert!(xml.contains(r#"min="-10.0" max="10.0""#));
    assert!(xml.contains(r#"description="Gain &lt;&amp;&gt;&quot;&apos; 100%""#));
}

#[test]
fn the_rule_check_catches_a_missing_output() {
    let xml =
        model_description::<Lag>().replace(r#"      <Unknown index="13" dependencies=""/>"#, "");
    let md = ModelDescription::parse(&xml, "test_lag").unwrap();
    let e = md.check_fmi_rules().unwrap_err().to_string();
    assert!(e.contains("Outputs"), "{e}");
    let xml = model_description::<Lag>().replace(
        r#"causality="input" variability="discrete""#,
        r#"causality="input" variability="continuous""#,
    );
    let e = ModelDescription::parse(&xml, "test_lag")
        .unwrap()
        .check_fmi_rules()
        .unwrap_err()
        .to_string();
    assert!(e.contains("only Real"), "{e}");
}
