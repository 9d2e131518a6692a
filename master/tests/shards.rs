//! Sharded campaigns through the binary: `srths campaign --shard K/N`, `srths campaign merge`
//! and `srths campaign status`. Shards run in a scrambled order, some killed with SIGKILL and
//! resumed (one over a torn last line), merge into the very bytes of an unsharded campaign;
//! merge refuses shards made with another seed, study or FMU binaries (naming the shard and the
//! setting) and reports missing and failed samples by index; a shard refuses a folder of other
//! settings before it runs anything. Needs the FMUs: `bash scripts/build-fmus` (or
//! `$SRTHS_FMU_DIR`).

mod campaign_common;
use campaign_common::{Env, data_rows, fails, ok};
use srths::fmu_backend::default_fmu_dir;
use std::io::Write;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A tiny campaign: 9 samples of 1 s of the record (+ 0.1 s of tail).
const TINY: [&str; 7] = [
    "--samples",
    "9",
    "--duration",
    "1",
    "--tail",
    "0.1",
    "--quiet",
];

/// The campaign of the kill-and-resume tests: 9 samples long enough (60 s simulated, some tens
/// of ms each) for a kill to land between the first row and the last.
const KILLABLE: [&str; 9] = [
    "--samples",
    "9",
    "--seed",
    "3",
    "--duration",
    "40",
    "--tail",
    "20",
    "--quiet",
];

impl Env {
    /// A shard `K/N` of the campaign `args` in `out` with the built FMUs, on one worker.
    fn shard(&self, args: &[&str], shard: &str, out: &Path) -> Command {
        let mut c = self.campaign(args, out, &default_fmu_dir());
        c.args(["--shard", shard, "--workers", "1"]);
        c
    }

    /// `srths campaign merge OUT`.
    fn merge(&self, out: &Path) -> Command {
        let mut c = self.srths(&["campaign", "merge"]);
        c.arg(out);
        c
    }

    /// `srths campaign status OUT`.
    fn status(&self, out: &Path) -> Command {
        let mut c = self.srths(&["campaign", "status"]);
        c.arg(out);
        c
    }
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn shard_csv(out: &Path, k: usize, n: usize) -> PathBuf {
    out.join("shards").join(format!("{k}-of-{n}.csv"))
}

fn shard_json(out: &Path, k: usize, n: usize) -> PathBuf {
    out.join("shards").join(format!("{k}-of-{n}.json"))
}

/// One line of `srths campaign status`: shard (or `all`), done, failed, missing, of, state.
#[derive(Debug, PartialEq)]
struct StatusLine {
    shard: String,
    done: usize,
    failed: usize,
    missing: usize,
    of: usize,
    state: String,
}

/// The table of `srths campaign status` (the lines after its header, up to the last `all`).
fn status_table(text: &str) -> Vec<StatusLine> {
    let mut out = Vec::new();
    for line in text
        .lines()
        .skip_while(|l| !l.starts_with("shard "))
        .skip(1)
    {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() < 5 {
            break;
        }
        let n = |i: usize| f[i].parse::<usize>().unwrap_or_else(|_| panic!("{line:?}"));
        out.push(StatusLine {
            shard: f[0].to_string(),
            done: n(1),
            failed: n(2),
            missing: n(3),
            of: n(4),
            state: f[5..].join(" "),
        });
        if f[0] == "all" {
            break;
        }
    }
    out
}

/// Runs shard `k/n` of `args` into `out` and kills it (SIGKILL) once its results file has a
/// data row and before it has all of them; the rows it had. A shard that finishes before the
/// kill lands (a slow poll on a busy host) is deleted and run again.
fn run_and_kill(env: &Env, args: &[&str], out: &Path, k: usize, n: usize, share: usize) -> usize {
    let csv = shard_csv(out, k, n);
    for _attempt in 0..5 {
        let mut child = env
            .shard(args, &format!("{k}/{n}"), out)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let start = Instant::now();
        let exited = loop {
            if data_rows(&csv) >= 1 {
                break None;
            }
            if let Some(status) = child.try_wait().unwrap() {
                break Some(status);
            }
            assert!(start.elapsed() < Duration::from_secs(120), "no progress");
            std::thread::sleep(Duration::from_millis(1));
        };
        let status = match exited {
            Some(s) => s,
            None => {
                child.kill().unwrap(); // SIGKILL
                child.wait().unwrap()
            }
        };
        let done = data_rows(&csv);
        if status.signal() == Some(libc::SIGKILL) && done < share {
            assert!(done >= 1);
            eprintln!("shard {k}/{n} killed after {done} of {share} rows");
            return done;
        }
        assert!(
            status.success() || status.signal() == Some(libc::SIGKILL),
            "shard {k}/{n}: {status}"
        );
        // Too late: the shard finished. Start it again from nothing.
        eprintln!("shard {k}/{n} finished before the kill ({done} rows): again");
        std::fs::remove_file(&csv).unwrap();
        std::fs::remove_file(shard_json(out, k, n)).unwrap();
    }
    panic!("shard {k}/{n} finished before every kill");
}

/// The unsharded campaign `args` in `whole`, then its `n` shards in `order` in `sharded`, those
/// in `killed` killed mid-run (their status says so and merge refuses them as unfinished),
/// the first killed one given a torn half line, then rerun; merge must give the same bytes.
fn shards_merge_to_the_unsharded_file(n: usize, order: &[usize], killed: &[usize]) {
    let args = &KILLABLE;
    let samples = 9;
    let env = Env::new();
    let (whole, sharded) = (env.path("whole"), env.path("sharded"));
    let mut sorted = order.to_vec();
    sorted.sort();
    assert_eq!(sorted, (0..n).collect::<Vec<_>>());
    let t = Instant::now();
    ok(&mut env.campaign(args, &whole, &default_fmu_dir()));
    let reference = std::fs::read(whole.join("results.csv")).unwrap();
    let reference_text = String::from_utf8(reference.clone()).unwrap();
    assert_eq!(data_rows(&whole.join("results.csv")), samples);
    let share = |k: usize| (k..samples).step_by(n).count();

    let mut done_before = Vec::new();
    for &k in order {
        if killed.contains(&k) {
            assert!(
                share(k) >= 2,
                "shard {k}/{n} is too small to be killed mid-run"
            );
            done_before.push((k, run_and_kill(&env, args, &sharded, k, n, share(k))));
        } else {
            let o = ok(&mut env.shard(args, &format!("{k}/{n}"), &sharded));
            assert!(
                o.contains(&format!("shard {k}/{n}: {} samples (0 resumed)", share(k))),
                "{o}"
            );
        }
    }

    // The killed shards are unfinished: status says so, merge refuses and writes nothing.
    let table = status_table(&ok(&mut env.status(&sharded)));
    assert_eq!(table.len(), n + 1, "{table:?}");
    for (k, done) in &done_before {
        let line = &table[*k];
        assert_eq!(line.shard, format!("{k}/{n}"));
        assert_eq!(
            (line.done, line.missing, line.state.as_str()),
            (*done, share(*k) - done, "running or stopped"),
            "{line:?}"
        );
    }
    let e = fails(&mut env.merge(&sharded));
    for (k, _) in &done_before {
        assert!(
            e.contains(&format!("shard {k}/{n} (unfinished): samples ")),
            "{e}"
        );
    }
    assert!(!sharded.join("results.csv").exists());

    // A torn last line in the first killed shard, as a kill in the middle of a write leaves it:
    // the first half of the line of one of its samples not yet written.
    let (k0, _) = done_before[0];
    let csv = shard_csv(&sharded, k0, n);
    let have = std::fs::read_to_string(&csv).unwrap();
    let line = reference_text
        .lines()
        .skip(1)
        .find(|l| {
            let s: usize = l.split(',').next().unwrap().parse().unwrap();
            s % n == k0 && !have.lines().any(|h| h.starts_with(&format!("{s},")))
        })
        .unwrap();
    let mut f = std::fs::OpenOptions::new().append(true).open(&csv).unwrap();
    f.write_all(&line.as_bytes()[..line.len() / 2]).unwrap();
    drop(f);

    // Rerun the killed shards (in reverse order): each resumes what it had.
    for (k, done) in done_before.iter().rev() {
        let o = ok(&mut env.shard(args, &format!("{k}/{n}"), &sharded));
        assert!(
            o.contains(&format!(
                "shard {k}/{n}: {} samples ({done} resumed): {} ok, 0 failed",
                share(*k),
                share(*k)
            )),
            "{o}"
        );
        let j = read_json(&shard_json(&sharded, *k, n));
        assert_eq!(j["status"]["completed"], true);
        assert_eq!(j["status"]["resumed_samples"], *done as u64);
    }

    let table = status_table(&ok(&mut env.status(&sharded)));
    assert_eq!(table.len(), n + 1, "{table:?}");
    for (k, line) in table[..n].iter().enumerate() {
        assert_eq!(
            *line,
            StatusLine {
                shard: format!("{k}/{n}"),
                done: share(k),
                failed: 0,
                missing: 0,
                of: share(k),
                state: "completed".into(),
            }
        );
    }
    assert_eq!(
        (table[n].shard.as_str(), table[n].done, table[n].missing),
        ("all", samples, 0)
    );

    let o = ok(&mut env.merge(&sharded));
    assert!(
        o.contains(&format!(
            "{samples} samples of {n} shards merged: {samples} ok, 0 failed"
        )),
        "{o}"
    );
    let merged = std::fs::read(sharded.join("results.csv")).unwrap();
    assert!(
        merged == reference,
        "merged:\n{}\nunsharded:\n{reference_text}",
        String::from_utf8_lossy(&merged)
    );
    let j = read_json(&sharded.join("campaign.json"));
    assert_eq!(j["status"]["completed"], true);
    assert_eq!(j["status"]["shards"], n as u64);
    assert_eq!(j["status"]["n_ok"], samples as u64);
    assert_eq!(j["status"]["n_failed"], 0);
    // The merged campaign records the unsharded one's settings.
    assert_eq!(
        j["settings"],
        read_json(&whole.join("campaign.json"))["settings"]
    );
    let status = ok(&mut env.status(&sharded));
    assert!(
        status.contains("all samples done; merged into results.csv"),
        "{status}"
    );
    eprintln!("{n} shards: {:.2} s", t.elapsed().as_secs_f64());
}

#[test]
fn one_shard_killed_and_resumed_merges_to_the_unsharded_file() {
    shards_merge_to_the_unsharded_file(1, &[0], &[0]);
}

#[test]
fn three_shards_two_killed_merge_to_the_unsharded_file() {
    shards_merge_to_the_unsharded_file(3, &[2, 0, 1], &[0, 2]);
}

#[test]
fn seven_shards_two_killed_merge_to_the_unsharded_file() {
    // 9 samples in 7 shards: shards 0 and 1 hold two samples, the others one.
    shards_merge_to_the_unsharded_file(7, &[5, 1, 3, 6, 0, 2, 4], &[1, 0]);
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Adds `documentation/extra.txt` to the FMU (zip) at `path`: other bytes, the same model.
fn add_harmless_file(path: &Path) {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .unwrap();
    let mut zip = zip::ZipWriter::new_append(file).unwrap();
    let options =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    zip.start_file("documentation/extra.txt", options).unwrap();
    zip.write_all(b"an extra file that changes nothing of the model\n")
        .unwrap();
    zip.finish().unwrap();
}

#[test]
fn merge_refuses_foreign_shards_naming_them_and_reports_missing_samples() {
    let env = Env::new();
    let seed = |s: &'static str| [&TINY[..], &["--seed", s]].concat();
    let base = seed("7");
    let real = env.path("real");
    for k in [1, 2, 0] {
        ok(&mut env.shard(&base, &format!("{k}/3"), &real));
    }
    let (csv, json) = (shard_csv(&real, 1, 3), shard_json(&real, 1, 3));
    let keep = (std::fs::read(&csv).unwrap(), std::fs::read(&json).unwrap());
    let campaign_fmus =
        read_json(&real.join("campaign.json"))["settings"]["backend"]["fmus"].clone();

    // Shard 1/3 replaced by the same shard of another campaign in `other`: merge refuses it,
    // naming the shard, its file and what changed, and writes no results.
    let swap_in = |other: &Path| -> String {
        std::fs::copy(shard_csv(other, 1, 3), &csv).unwrap();
        std::fs::copy(shard_json(other, 1, 3), &json).unwrap();
        let e = fails(&mut env.merge(&real));
        assert!(
            e.contains("shard 1/3 (")
                && e.contains("1-of-3.json")
                && e.contains("was made with other settings than the campaign's"),
            "{e}"
        );
        assert!(!real.join("results.csv").exists());
        std::fs::write(&csv, &keep.0).unwrap();
        std::fs::write(&json, &keep.1).unwrap();
        e
    };

    // (a) another seed.
    let other = env.path("seed");
    ok(&mut env.shard(&seed("8"), "1/3", &other));
    let e = swap_in(&other);
    assert!(e.contains("seed: campaign 7, shard 8"), "{e}");
    assert!(e.contains("design_sha256: campaign "), "{e}");

    // (b) another study: the damper's V_max set.
    let other = env.path("study");
    let study = [&base[..], &["--set", "damper.V_max=2"]].concat();
    ok(&mut env.shard(&study, "1/3", &other));
    let e = swap_in(&other);
    assert!(
        e.contains("units[1].parameters.V_max: campaign null, shard 2"),
        "{e}"
    );
    assert!(!e.contains("seed:"), "{e}");

    // (c) other FMU binaries: the damper's FMU with one more (harmless) file in its zip.
    let fmus = env.path("fmus");
    copy_dir(&default_fmu_dir(), &fmus);
    add_harmless_file(&fmus.join("srths_damper.fmu"));
    let other = env.path("binaries");
    let mut c = env.campaign(&base, &other, &fmus);
    let o = ok(c.args(["--shard", "1/3", "--workers", "1"]));
    assert!(
        o.contains("3 ok, 0 failed"),
        "the modified FMU still runs: {o}"
    );
    let other_fmus = read_json(&other.join("campaign.json"))["settings"]["backend"]["fmus"].clone();
    let (was, now) = (
        campaign_fmus["damper"]["sha256"].as_str().unwrap(),
        other_fmus["damper"]["sha256"].as_str().unwrap(),
    );
    assert_ne!(was, now);
    // Only the damper's digest differs: same GUID, same other FMUs.
    assert_eq!(
        campaign_fmus["damper"]["guid"],
        other_fmus["damper"]["guid"]
    );
    assert_eq!(campaign_fmus["structure"], other_fmus["structure"]);
    let e = swap_in(&other);
    assert!(
        e.contains(&format!(
            "backend.fmus.damper.sha256: campaign \"{was}\", shard \"{now}\""
        )),
        "{e}"
    );
    assert_eq!(
        e.matches(": campaign ").count(),
        1,
        "only the digest changed: {e}"
    );

    // With its own shard back, the folder merges.
    let o = ok(&mut env.merge(&real));
    assert!(
        o.contains("9 samples of 3 shards merged: 9 ok, 0 failed"),
        "{o}"
    );

    // A shard never run: merge reports its samples by index, exits 1, writes no results.
    let partial = env.path("partial");
    for k in [1, 0] {
        ok(&mut env.shard(&base, &format!("{k}/3"), &partial));
    }
    let e = fails(&mut env.merge(&partial));
    assert!(
        e.contains("cannot merge, samples are missing")
            && e.contains("shard 2/3 (not started): samples 2, 5, 8"),
        "{e}"
    );
    assert!(!e.contains("shard 0/3") && !e.contains("shard 1/3"), "{e}");
    assert!(!partial.join("results.csv").exists());
    assert_eq!(
        read_json(&partial.join("campaign.json"))["status"]["completed"],
        false
    );
    let table = status_table(&ok(&mut env.status(&partial)));
    assert_eq!(
        table[2],
        StatusLine {
            shard: "2/3".into(),
            done: 0,
            failed: 0,
            missing: 3,
            of: 3,
            state: "not started".into(),
        }
    );
    assert_eq!((table[3].done, table[3].missing), (6, 3));
}

#[test]
fn a_shard_refuses_a_folder_of_other_settings_before_running() {
    let env = Env::new();
    let base = [&TINY[..], &["--seed", "7"]].concat();

    // A sharded folder (campaign.json written by its first shard) and an unsharded one.
    let sharded = env.path("sharded");
    ok(&mut env.shard(&base, "0/3", &sharded));
    let whole = env.path("whole");
    ok(&mut env.campaign(&base, &whole, &default_fmu_dir()));

    let built = default_fmu_dir();
    let fmus = env.path("fmus");
    copy_dir(&built, &fmus);
    add_harmless_file(&fmus.join("srths_structure.fmu"));

    for out in [&sharded, &whole] {
        let before = std::fs::read(out.join("campaign.json")).unwrap();
        let cases: [(Vec<&str>, &Path, &str); 3] = [
            (
                [&TINY[..], &["--seed", "8"]].concat(),
                &built,
                "seed: recorded 7, requested 8",
            ),
            (
                [&base[..], &["--set", "damper.V_max=2"]].concat(),
                &built,
                "units[1].parameters.V_max: recorded null, requested 2",
            ),
            (
                base.clone(),
                &fmus,
                "backend.fmus.structure.sha256: recorded ",
            ),
        ];
        for (args, fmu_dir, changed) in cases {
            let mut c = env.campaign(&args, out, fmu_dir);
            let e = fails(c.args(["--shard", "1/3", "--workers", "1"]));
            assert!(
                e.contains("campaign.json holds a campaign with other settings")
                    && e.contains(changed),
                "{e}"
            );
            // Nothing ran and nothing was written.
            assert!(!shard_csv(out, 1, 3).exists(), "{e}");
            assert!(!shard_json(out, 1, 3).exists(), "{e}");
            assert_eq!(std::fs::read(out.join("campaign.json")).unwrap(), before);
        }
    }
    assert!(!whole.join("shards").exists());
}

/// The paper's study with L_c normal around 0.1 m (std 0.5 m): some samples draw L_c <= 0,
/// which the structure FMU refuses, or a frame so soft that its state diverges.
fn failing_study(env: &Env) -> PathBuf {
    let paper = Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies/paper.toml");
    let text = std::fs::read_to_string(paper).unwrap();
    let lognormal = "distribution = { kind = \"lognormal\", mean = 0.635, std = 0.127 }";
    assert_eq!(
        text.matches(lognormal).count(),
        1,
        "studies/paper.toml changed"
    );
    let path = env.path("failing.toml");
    std::fs::write(
        &path,
        text.replace(
            lognormal,
            "distribution = { kind = \"normal\", mean = 0.1, std = 0.5 }",
        ),
    )
    .unwrap();
    path
}

/// The rows of a results file, as CSV records.
fn records(path: &Path) -> Vec<csv::StringRecord> {
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap())
        .collect()
}

#[test]
fn failed_samples_in_shards_are_reported_by_index_and_kept_as_failed_rows() {
    let env = Env::new();
    let study = failing_study(&env);
    let args = [&["--study", study.to_str().unwrap()], &TINY[..]].concat();
    let whole = env.path("whole");
    ok(&mut env.campaign(&args, &whole, &default_fmu_dir()));
    let reference = records(&whole.join("results.csv"));
    let failed: Vec<usize> = reference
        .iter()
        .filter(|r| &r[12] == "failed")
        .map(|r| r[0].parse().unwrap())
        .collect();
    assert!(
        !failed.is_empty() && failed.len() < 9,
        "the study should fail some samples, not all: {failed:?}"
    );

    let sharded = env.path("sharded");
    for k in [2, 0, 1] {
        let o = ok(&mut env.shard(&args, &format!("{k}/3"), &sharded));
        let mine = failed.iter().filter(|&&s| s % 3 == k).count();
        assert!(
            o.contains(&format!("{} ok, {mine} failed", 3 - mine)),
            "{o}"
        );
    }
    let table = status_table(&ok(&mut env.status(&sharded)));
    for (k, line) in table[..3].iter().enumerate() {
        let mine = failed.iter().filter(|&&s| s % 3 == k).count();
        assert_eq!(
            (line.done, line.failed, line.missing, line.state.as_str()),
            (3 - mine, mine, 0, "completed"),
            "{line:?}"
        );
    }
    assert_eq!(
        (table[3].done, table[3].failed, table[3].missing),
        (9 - failed.len(), failed.len(), 0)
    );

    let o = ok(&mut env.merge(&sharded));
    assert!(
        o.contains(&format!(
            "9 samples of 3 shards merged: {} ok, {} failed",
            9 - failed.len(),
            failed.len()
        )),
        "{o}"
    );
    let listed: Vec<usize> = o
        .lines()
        .filter_map(|l| l.trim().strip_prefix("sample "))
        .map(|l| l.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(listed, failed, "{o}");

    let merged = records(&sharded.join("results.csv"));
    assert_eq!(merged.len(), 9);
    for (m, r) in merged.iter().zip(&reference) {
        let s: usize = m[0].parse().unwrap();
        if failed.contains(&s) {
            assert_eq!(&m[12], "failed");
            // The reason names the unit that failed (L_c <= 0 is refused by the structure; a
            // frame so soft that the damper's state diverges fails there).
            assert!(
                ["structure", "damper"].iter().any(|u| m[13].contains(u)),
                "reason: {}",
                &m[13]
            );
            assert!((7..12).all(|j| m[j].is_empty()), "{m:?}");
            assert!(o.contains(&format!("sample {s} failed: ")), "{o}");
        } else {
            assert_eq!((&m[12], &m[13]), ("ok", ""));
        }
        // The inputs, QoIs and status as the unsharded campaign wrote them.
        assert_eq!(
            m.iter().take(13).collect::<Vec<_>>(),
            r.iter().take(13).collect::<Vec<_>>()
        );
    }
    // The same bytes, the failure reasons included.
    assert_eq!(
        std::fs::read(sharded.join("results.csv")).unwrap(),
        std::fs::read(whole.join("results.csv")).unwrap()
    );
    let j = read_json(&sharded.join("campaign.json"));
    assert_eq!(j["status"]["completed"], true);
    assert_eq!(j["status"]["n_failed"], failed.len() as u64);
    assert_eq!(j["status"]["n_ok"], (9 - failed.len()) as u64);
}

/// Regression: the failed rows' reasons named the importer's instance `{unit}-{runs}`, with the
/// number of runs the worker's factory had made, so a sharded, resumed or differently
/// scheduled campaign wrote other bytes than an unsharded one. Instances are now named after
/// their unit.
#[test]
fn failed_rows_are_the_same_bytes_on_any_schedule() {
    let env = Env::new();
    let study = failing_study(&env);
    let args = [&["--study", study.to_str().unwrap()], &TINY[..]].concat();
    // On one worker the unsharded campaign runs sample s as its (s+1)-th run; shard 2/3 runs
    // sample 2 as its first, so the names differ whatever the timing.
    let whole = env.path("whole");
    ok(env
        .campaign(&args, &whole, &default_fmu_dir())
        .args(["--workers", "1"]));
    let sharded = env.path("sharded");
    for k in [2, 0, 1] {
        ok(&mut env.shard(&args, &format!("{k}/3"), &sharded));
    }
    ok(&mut env.merge(&sharded));
    let text = |p: &Path| std::fs::read_to_string(p).unwrap();
    assert_eq!(
        text(&sharded.join("results.csv")),
        text(&whole.join("results.csv"))
    );
}

/// Regression: a shard's results without its JSON are rows of unknown settings; `srths
/// campaign` refuses to resume such a file, and merge merged it silently. It now refuses.
#[test]
fn merge_refuses_a_shard_csv_without_its_json() {
    let env = Env::new();
    let base = [&TINY[..], &["--seed", "7"]].concat();
    let real = env.path("real");
    for k in 0..3 {
        ok(&mut env.shard(&base, &format!("{k}/3"), &real));
    }
    let other = env.path("other");
    let study = [&base[..], &["--set", "damper.V_max=0"]].concat();
    ok(&mut env.shard(&study, "1/3", &other));
    std::fs::copy(shard_csv(&other, 1, 3), shard_csv(&real, 1, 3)).unwrap();
    std::fs::remove_file(shard_json(&real, 1, 3)).unwrap();
    let e = fails(&mut env.merge(&real));
    assert!(e.contains("shard 1/3") && e.contains("1-of-3.json"), "{e}");
    assert!(!real.join("results.csv").exists());
}

#[test]
fn a_shard_of_another_split_is_refused_before_running() {
    let env = Env::new();
    let out = env.path("c");
    ok(&mut env.shard(&TINY, "0/3", &out));
    let e = fails(&mut env.shard(&TINY, "0/2", &out));
    assert!(
        e.contains("is a campaign in 3 shards: run its shards as K/3, not 0/2"),
        "{e}"
    );
    assert!(!shard_csv(&out, 0, 2).exists());
}
