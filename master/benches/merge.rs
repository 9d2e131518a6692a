//! The cost of sharding, side by side in one run (`cargo bench -p srths --bench merge`): merging
//! a 100,000-sample campaign of the paper's study from 4 shards (target: under 2 s), and its
//! `status`, against writing the same rows unsharded. The rows are the real design's inputs
//! with made-up QoIs (running 1e5 hybrid runs is not the point here).

use srths::campaign::results_file::{Outcome, ResultRow, ResultsFile};
use srths::campaign::shard::{SHARDS_DIR, Shard};
use srths::campaign::{CAMPAIGN_JSON, CampaignSettings};
use srths::fmu_backend::default_fmu_dir;
use srths::{BackendKind, Session};
use std::time::Instant;

const SAMPLES: usize = 100_000;
const SHARDS: usize = 4;

fn main() {
    let mut s = Session::paper(&default_fmu_dir(), BackendKind::Rust).expect("the paper study");
    let c = s.system.study.campaign.as_mut().expect("a campaign");
    c.samples = SAMPLES;
    let t = Instant::now();
    let design = srths::campaign::design::design(c);
    let t_design = t.elapsed().as_secs_f64();
    let settings =
        CampaignSettings::new(&s.system, &s.record, s.backend.as_ref(), &design).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let header = &settings.results_columns;
    let row = |k: usize| ResultRow {
        sample: k,
        inputs: design[k].clone(),
        outcome: Outcome::Ok(vec![1e-4 + k as f64 * 1e-9, 180.0, 0.0, 0.9, 0.7]),
    };
    let record = |status: serde_json::Value| {
        serde_json::json!({
            "study": "bench", "settings": settings, "surrogate": s.system.study.surrogate,
            "status": status,
        })
    };
    let write = |path: &std::path::Path, v: &serde_json::Value| {
        std::fs::write(path, serde_json::to_string_pretty(v).unwrap()).unwrap()
    };

    // The unsharded file, written row by row as a campaign writes it, then finalized.
    let t = Instant::now();
    let whole = dir.path().join("whole.csv");
    let mut f = ResultsFile::open(&whole, header, &design, false, false).unwrap();
    for k in 0..SAMPLES {
        f.append(&row(k)).unwrap();
    }
    f.finalize().unwrap();
    let t_whole = t.elapsed().as_secs_f64();

    // The same rows in 4 shards.
    let camp = dir.path().join("sharded");
    std::fs::create_dir_all(camp.join(SHARDS_DIR)).unwrap();
    write(
        &camp.join(CAMPAIGN_JSON),
        &record(serde_json::json!({ "completed": false, "shards": SHARDS })),
    );
    for index in 0..SHARDS {
        let sh = Shard {
            index,
            count: SHARDS,
        };
        let folder = camp.join(SHARDS_DIR);
        let mut f =
            ResultsFile::open(&folder.join(sh.csv_name()), header, &design, false, false).unwrap();
        for k in sh.samples(SAMPLES) {
            f.append(&row(k)).unwrap();
        }
        f.finalize().unwrap();
        write(
            &folder.join(sh.json_name()),
            &record(serde_json::json!({ "completed": true })),
        );
    }

    let t = Instant::now();
    let r = srths::campaign::merge::merge(&camp).unwrap();
    let t_merge = t.elapsed().as_secs_f64();
    assert_eq!(r.n_ok, SAMPLES);
    assert_eq!(
        std::fs::read(camp.join("results.csv")).unwrap(),
        std::fs::read(&whole).unwrap(),
        "the merged file is the unsharded one"
    );
    let t = Instant::now();
    srths::campaign::merge::status(&camp).unwrap();
    let t_status = t.elapsed().as_secs_f64();
    println!("campaign shards, {SAMPLES} samples of the paper's study in {SHARDS} shards:");
    println!("  the design alone (LHS + inverse CDFs)     : {t_design:7.3} s");
    println!(
        "  merge (design, read and check every row, write): {t_merge:7.3} s (target < 2 s); byte-identical to the unsharded file"
    );
    println!("  status                                    : {t_status:7.3} s");
    println!(
        "  for scale: writing the {SAMPLES} rows unsharded, row by row, and finalizing: {t_whole:.3} s"
    );
}
