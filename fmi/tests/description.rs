//! The model description generated for the test model obeys the basic FMI 2.0 rules, read
//! back with the ABI test host's reader.

mod common;

use common::Lag;
use srths_abi_tests::{ModelDescription, VarType};
use srths_fmi::{Model, guid, model_description};

fn parsed() -> ModelDescription {
    ModelDescription::parse(&model_description::<Lag>()).expect("well-formed XML")
}

#[test]
fn the_generated_description_obeys_fmi_rules() {
    let md = parsed();
    md.check_fmi_rules().unwrap();
    assert_eq!(md.guid, guid::<Lag>());
    assert_eq!(md.model_identifier(), "test_lag");
    assert_eq!(md.default_step, Some(0.0078125));
    assert_eq!(
        md.log_categories,
        [
            "logEvents",
            "logStatusWarning",
            "logStatusError",
            "logStatusFatal"
        ]
    );
    // Index order = variable-table order = value references.
    assert_eq!(md.variables.len(), Lag::VARIABLES.len());
    for (i, (x, v)) in md.variables.iter().zip(Lag::VARIABLES).enumerate() {
        assert_eq!(
            (x.name.as_str(), x.vr, x.index_comment),
            (v.name, v.vr, Some(i + 1))
        );
        assert_eq!(format!("{:?}", x.ty.expect("type")), v.type_name());
    }
    // Every output listed, with its direct feedthrough: err (index 12) on u (index 7).
    let outputs: Vec<(usize, Option<Vec<usize>>)> = md
        .outputs
        .iter()
        .map(|u| (u.index, u.dependencies.clone()))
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
    let initial: Vec<usize> = md.initial_unknowns.iter().map(|u| u.index).collect();
    assert_eq!(initial, [6, 11, 12, 13, 14, 15]);
    // Start values of every type and attribute escaping survive the XML.
    assert_eq!(md.variable("label").attrs["start"], "lag");
    assert_eq!(md.variable("frozen").attrs["start"], "false");
    assert_eq!(md.variable("count_start").attrs["min"], "0");
    assert_eq!(md.variable("count_start").attrs["max"], "1000");
    assert_eq!(md.variable("tau").real_start(), Some(0.1));
    assert_eq!(md.variable("tau").attrs["unit"], "s");
    assert_eq!(md.variable("tag").ty, Some(VarType::String));
    let k = md.variable("k");
    assert_eq!(
        (k.attrs["min"].as_str(), k.attrs["max"].as_str()),
        ("-10.0", "10.0")
    );
    let xml = model_description::<Lag>();
    assert!(xml.contains(r#"description="Gain &lt;&amp;&gt;&quot;&apos; 100%""#));
}

#[test]
fn the_rule_check_catches_a_missing_output() {
    let xml =
        model_description::<Lag>().replace(r#"      <Unknown index="13" dependencies=""/>"#, "");
    let md = ModelDescription::parse(&xml).unwrap();
    let e = md.check_fmi_rules().unwrap_err();
    assert!(e.contains("Outputs"), "{e}");
    let xml = model_description::<Lag>().replace(
        r#"causality="input" variability="discrete""#,
        r#"causality="input" variability="continuous""#,
    );
    let e = ModelDescription::parse(&xml)
        .unwrap()
        .check_fmi_rules()
        .unwrap_err();
    assert!(e.contains("only Real"), "{e}");
}
