//! probe
use srths::fmu_backend::default_fmu_dir;
use srths::study::Study;
use srths::{BackendKind, Session};
use std::path::Path;

const PAPER: &str = include_str!("../../studies/paper.toml");

fn edit(from: &str, to: &str) -> String {
    assert_eq!(PAPER.matches(from).count(), 1, "{from:?}");
    PAPER.replacen(from, to, 1)
}

fn err(text: &str, sets: &[&str]) -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies");
    let r = Study::parse("study.toml", text, &dir, &default_fmu_dir()).and_then(|mut s| {
        s.apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())?;
        Session::open(s, BackendKind::Fmu)
    });
    match r {
        Ok(_) => "OK (no error)".into(),
        Err(e) => format!("{e:#}"),
    }
}

#[test]
fn probe() {
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        ("syntax", edit("\"structure.x[1] -> controller.x_ref\",", "\"structure.x[1] -> controller.x_ref\""), vec![]),
        ("syntax2", edit("samples = 200", "samples = 200 200"), vec![]),
        ("unknown unit", edit("\"controller.u -> damper.u\"", "\"controler.u -> damper.u\""), vec![]),
        ("unknown var", edit("controller.x_ref", "controller.xref"), vec![]),
        ("output as input", edit("    \"damper.f_measured -> structure.f\",\n", "    \"damper.f_measured -> structure.f\",\n    \"structure.x[2] -> damper.x_m\",\n"), vec![]),
        ("fed twice", edit("    \"damper.f_measured -> structure.f\",\n", "    \"damper.f_measured -> structure.f\",\n    \"structure.x[2] -> damper.u\",\n"), vec![]),
        ("range", edit("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", "fmu = \"{fmu_dir}/srths_damper.fmu\"\nparameters = { V_max = -1 }\n"), vec![]),
        ("range2", edit("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", "fmu = \"{fmu_dir}/srths_damper.fmu\"\nparameters = { V_max = -1.5 }\n"), vec![]),
        ("neg std", edit("std = 0.127", "std = -0.127"), vec![]),
        ("uniform", edit("{ kind = \"lognormal\", mean = 0.635, std = 0.127 }", "{ kind = \"uniform\", lower = 0.9, upper = 0.5 }"), vec![]),
        ("kind", edit("{ kind = \"lognormal\", mean = 0.635, std = 0.127 }", "{ kind = \"lognormel\", mean = 0.635, std = 0.127 }"), vec![]),
        ("dist field", edit("{ kind = \"lognormal\", mean = 0.635, std = 0.127 }", "{ kind = \"lognormal\", mean = 0.635, sd = 0.127 }"), vec![]),
        ("dist missing", edit("{ kind = \"lognormal\", mean = 0.635, std = 0.127 }", "{ kind = \"lognormal\", mean = 0.635 }"), vec![]),
        ("drives missing", edit("drives = [\"structure.a_g\"]", "drives = [\"structure.ag\"]"), vec![]),
        ("drives output", edit("drives = [\"structure.a_g\"]", "drives = [\"structure.a_g\", \"structure.x[1]\"]"), vec![]),
        ("qoi unrecorded", edit("signal = \"f_N\"", "signal = \"f_measured\""), vec![]),
        ("dup unit", edit("name = \"controller\"", "name = \"damper\""), vec![]),
        ("unconnected", edit("    \"controller.u -> damper.u\",\n", ""), vec![]),
        ("param type", edit("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", "fmu = \"{fmu_dir}/srths_damper.fmu\"\nparameters = { V_max = \"high\" }\n"), vec![]),
        ("param int", edit("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", "fmu = \"{fmu_dir}/srths_damper.fmu\"\nparameters = { noise_seed = 1.5 }\n"), vec![]),
        ("param unknown", edit("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", "fmu = \"{fmu_dir}/srths_damper.fmu\"\nparameters = { Vmax = 2.0 }\n"), vec![]),
        ("param array", edit("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", "fmu = \"{fmu_dir}/srths_damper.fmu\"\nparameters = { V_max = [2.0] }\n"), vec![]),
        ("set unit", PAPER.to_string(), vec!["dampr.V_max=1"]),
        ("set var", PAPER.to_string(), vec!["damper.Vmax=1"]),
        ("set noeq", PAPER.to_string(), vec!["damper.V_max"]),
        ("set range", PAPER.to_string(), vec!["damper.V_max=-2"]),
        ("set output", PAPER.to_string(), vec!["damper.f=2"]),
        ("top key", edit("title = ", "titel = "), vec![]),
        ("top key2", edit("[surrogate]\n", "[surogate]\n"), vec![]),
        ("section key", edit("samples = 200", "sample = 200"), vec![]),
        ("calc param", edit("target = \"structure.zeta\"", "target = \"structure.omega[1]\""), vec![]),
        ("output target", edit("target = \"structure.zeta\"", "target = \"structure.x[1]\""), vec![]),
        ("int target", edit("target = \"structure.zeta\"", "target = \"damper.noise_seed\""), vec![]),
        ("surrogate qoi", edit("qois = [\"qoi_mean_abs_x1\", \"qoi_mean_abs_f\"]", "qois = [\"qoi_mean_abs_x1\", \"qoi_mean_abs_F\"]"), vec![]),
        ("missing fmu", edit("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", ""), vec![]),
        ("fmu not found", edit("{fmu_dir}/srths_damper.fmu", "{fmu_dir}/srths_dampr.fmu"), vec![]),
        ("samples type", edit("samples = 200", "samples = \"200\""), vec![]),
        ("stat", edit("stat = \"j3\"", "stat = \"j4\""), vec![]),
        ("neg support", edit("{ kind = \"lognormal\", mean = 0.635, std = 0.127 }", "{ kind = \"uniform\", lower = -0.5, upper = 0.5 }"), vec![]),
        ("normal support", edit("{ kind = \"lognormal\", mean = 0.635, std = 0.127 }", "{ kind = \"normal\", mean = 0.635, std = 0.127 }"), vec![]),
        ("excitation param", edit("target = \"structure.zeta\"", "target = \"excitation.scale\""), vec![]),
        ("signal unknown", edit("from = \"damper.voltage\"", "from = \"damper.volt\""), vec![]),
        ("connection arrow", edit("\"controller.u -> damper.u\"", "\"controller.u => damper.u\""), vec![]),
        ("ref column", edit("L_c = 0.8513", "Lc = 0.8513"), vec![]),
        ("step", edit("step = 0.000244140625", "step = -1.0"), vec![]),
        ("unit excitation", edit("name = \"controller\"", "name = \"excitation\""), vec![]),
        ("dup column", edit("column = \"M\"", "column = \"L_c\""), vec![]),
        ("dup target", edit("target = \"structure.m\"", "target = \"structure.L_c\""), vec![]),
        ("qoi dup", edit("column = \"J3\"", "column = \"J2\""), vec![]),
        ("tracking sig", edit("stat = \"mean_abs\"\nsignal = \"x1_m\"", "stat = \"j1\"\nsignal = \"x1_m\""), vec![]),
        ("units str", edit("[[system.units]]\nname = \"structure\"", "units = 3\n[[system.unitsx]]\nname = \"structure\""), vec![]),
        ("conn str", edit("connections = [", "connections = \"a\"\nconnectionsx = ["), vec![]),
        ("step str", edit("step = 0.000244140625", "step = \"fast\""), vec![]),
        ("step int", edit("step = 0.000244140625", "step = 1"), vec![]),
        ("col neg", edit("tail = 10.0 ", "column = -1\ntail = 10.0 "), vec![]),
        ("system int", edit("title = ", "system = 3\ntitle = "), vec![]),
        ("no output", edit("[output]", "[outputx]"), vec![]),
        ("window", edit("label = \"mean |x1|\"", "label = \"mean |x1|\"\nwindow = \"all\""), vec![]),
        ("dup key", edit("intensity = 0.4 ", "intensity = 0.4\nintensity = 0.5 "), vec![]),
        ("unterminated", edit("title = \"Paper: SI reading of the damper constants\"", "title = \"Paper: SI reading of the damper constants"), vec![]),
        ("label int", edit("label = \"mean |x1|\"", "label = 3"), vec![]),
        ("ref total str", edit("L_c = 0.8513", "L_c = \"x\""), vec![]),
        ("qoi unknown key", edit("label = \"mean |x1|\"", "lable = \"mean |x1|\""), vec![]),
        ("signal unknown key", edit("{ column = \"x2_m\", from", "{ column = \"x2_m\", form"), vec![]),
        ("design", edit("design = \"lhs\"", "design = \"sobol\""), vec![]),
    ];
    for (name, text, sets) in cases {
        eprintln!("=== {name}\n{}\n", err(&text, &sets));
    }
}
