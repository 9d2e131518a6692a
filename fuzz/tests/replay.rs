//! Regression cases of the fuzzers: every committed seed (`fuzz/corpus/<target>/`) and every
//! crash or hang the fuzzers ever found (`fuzz/crashes/<target>/`, written by `scripts/fuzz`)
//! is replayed through the target binary in a child process (so an abort, a signal or a hang
//! is seen as such), under a memory cap and a time limit.
//!
//! The crashes of the defects of issue 12 found before their fixes are listed in [`KNOWN`] and
//! replayed by one test per item. A crash found while its fix is being made elsewhere can be
//! listed there with an ignored test until the fix lands.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Address-space cap of a replay (bytes): a hostile input may ask for more, never get it.
const MEMORY_CAP: u64 = 4 << 30;
/// Wall-clock limit of one replay process (all the files of one target; each input takes
/// milliseconds, a hang found by the fuzzer took more than its 1 s limit).
const TIME_LIMIT: Duration = Duration::from_secs(20);

/// Crash inputs of the defects of issue 12 the fuzzers found before their fixes: (target, file
/// in fuzz/crashes/<target>/, the item of issue 12). Each item has its own test below (all
/// fixed: none is ignored any more).
const KNOWN: &[(&str, &str, u32)] = &[
    // A symlink entry declaring 2^62 bytes: the zip crate's extract allocates it (SIGABRT).
    ("archive", "crash-symlink-size-2pow62", 1),
    // AT2 headers with NPTS near 1e16 or beyond usize: Vec::with_capacity(NPTS) aborts or
    // panics with "capacity overflow".
    ("record", "crash-2a1ceb842ee199b2", 7),
    ("record", "crash-2ab1d675eaec3f0b", 7),
    ("record", "crash-d45fec9ccb5ab4c8", 7),
    ("record", "crash-fd69ea20646aeb88", 7),
    ("record", "crash-758843520c405cf6", 7),
    ("record", "crash-d9de6fd358a3ee6a", 7),
    ("record", "crash-ff5dd82ea8c6d99d", 7),
    ("record", "crash-5fb176c51278e9fe", 7),
    // fmi2DoStep with a huge h (4e97 and 4e182 in the controller, 6e91 and 7e125 in the damper,
    // 5.6e5 to 8.5e151 in the structure): the internal step loop runs for hours or forever.
    ("abi_controller", "hang-0c9f1b686c7c46b7", 8),
    ("abi_controller", "hang-1d2ee0970acbd9ef", 8),
    ("abi_controller", "hang-21bdedf2b8c43ca4", 8),
    ("abi_controller", "hang-502498ecb72e0fc7", 8),
    ("abi_controller", "hang-ab12bc9cd5b148ad", 8),
    ("abi_structure", "hang-040c9d2fc72aab0b", 8),
    ("abi_structure", "hang-7dc64b410f0ef947", 8),
    ("abi_structure", "hang-e0d9d105a9cc7d22", 8),
    ("abi_structure", "hang-f7ebd154c863f342", 8),
    ("abi_structure", "hang-39b21ceb4c2424c8", 8),
    ("abi_structure", "hang-bffa434638a6f48f", 8),
    ("abi_structure", "hang-953f0fdad81377b3", 8),
    ("abi_structure", "hang-9ba25f2f3e1dd580", 8),
    ("abi_structure", "hang-a7c9e119fece9507", 8),
    ("abi_damper", "hang-606de59dbe83d935", 8),
    ("abi_damper", "hang-fe1e7de079cb5590", 8),
    ("abi_damper", "hang-905fff57b4160ea6", 8),
    ("abi_damper", "hang-be56945ebef28b38", 8),
    ("abi_damper", "hang-a48dc8d2e7a5aee2", 8),
    ("abi_damper", "hang-2ed9f0f89ddece58", 8),
    ("abi_damper", "hang-b638926ee1d408b3", 8),
    ("abi_damper", "hang-e00bf3d2bc18ed54", 8),
    ("abi_controller", "hang-6515be29e816ba81", 8),
    ("abi_controller", "hang-390027f48a1a51d8", 8),
    ("abi_controller", "hang-a35772286ee428ac", 8),
    ("abi_controller", "hang-97d6bdef110dd3fa", 8),
    ("abi_controller", "hang-348634487106affc", 8),
    ("abi_controller", "hang-5f7f17f1cf8210e4", 8),
    ("abi_controller", "hang-f54d9be496ea0eaf", 8),
    ("abi_damper", "hang-40c6dc79ebd1dd56", 8),
    ("abi_damper", "hang-862f18b1432666f7", 8),
    ("abi_damper", "hang-c5e8006e48da0280", 8),
    ("abi_damper", "hang-d213f7c8af846498", 8),
    ("abi_damper", "hang-d5ed5464881f02d1", 8),
    ("abi_damper", "hang-f7093727a9011986", 8),
    ("abi_structure", "hang-542b0790ccb7598c", 8),
    ("abi_structure", "hang-9a1a8f5f0240e5cf", 8),
    ("abi_structure", "hang-bd11a245e3ce22dd", 8),
    // fmi2ExitInitializationMode returns fmi2OK with the structure's output a[1] = NaN.
    ("abi_structure", "crash-9c8156294ff87cb3", 9),
];

/// Replays the [`KNOWN`] cases of one item of issue 12.
fn replay_known(item: u32) {
    let mut failures = Vec::new();
    for target in TARGETS {
        let inputs: Vec<PathBuf> = KNOWN
            .iter()
            .filter(|&&(t, _, i)| t == *target && i == item)
            .map(|&(t, name, _)| fuzz_dir().join("crashes").join(t).join(name))
            .collect();
        if inputs.is_empty() {
            continue;
        }
        if let Err(e) = replay(target, &inputs) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn known_item_1_symlink_entry_of_2pow62_bytes() {
    replay_known(1);
}

#[test]
fn known_item_7_at2_npts_beyond_memory() {
    replay_known(7);
}

#[test]
fn known_item_9_non_finite_output_with_fmi2ok() {
    replay_known(9);
}

#[test]
fn known_item_8_do_step_with_a_huge_h_never_returns() {
    replay_known(8);
}

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_owned()
}

/// The target binary built with this test (replay mode).
fn binary(target: &str) -> PathBuf {
    let exe = match target {
        "archive" => env!("CARGO_BIN_EXE_archive"),
        "model_description" => env!("CARGO_BIN_EXE_model_description"),
        "record" => env!("CARGO_BIN_EXE_record"),
        "abi_structure" => env!("CARGO_BIN_EXE_abi_structure"),
        "abi_damper" => env!("CARGO_BIN_EXE_abi_damper"),
        "abi_controller" => env!("CARGO_BIN_EXE_abi_controller"),
        other => panic!("unknown fuzz target {other}"),
    };
    PathBuf::from(exe)
}

const TARGETS: &[&str] = &[
    "archive",
    "model_description",
    "record",
    "abi_structure",
    "abi_damper",
    "abi_controller",
];

/// The files of `fuzz/<folder>/<target>/` (none if the folder does not exist), sorted.
fn files(folder: &str, target: &str) -> Vec<PathBuf> {
    let dir = fuzz_dir().join(folder).join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut v: Vec<PathBuf> = entries
        .map(|e| e.expect("a folder entry").path())
        .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != "README.md"))
        .collect();
    v.sort();
    v
}

/// Replays `inputs` through `target`'s binary; Err(what happened) unless it exits 0 in time.
fn replay(target: &str, inputs: &[PathBuf]) -> Result<(), String> {
    use std::os::unix::process::CommandExt;
    let mut command = Command::new(binary(target));
    command
        .args(inputs)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    // SAFETY: setrlimit is async-signal-safe; nothing else runs between fork and exec.
    unsafe {
        command.pre_exec(|| {
            let lim = libc::rlimit {
                rlim_cur: MEMORY_CAP,
                rlim_max: MEMORY_CAP,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let mut child = command.spawn().expect("the fuzz target binary starts");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waiting for the replay") {
            break Some(s);
        }
        if start.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut stderr = String::new();
    if let Some(mut e) = child.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut stderr);
    }
    let tail: String = {
        let lines: Vec<&str> = stderr.lines().collect();
        lines[lines.len().saturating_sub(25)..].join("\n")
    };
    match status {
        Some(s) if s.success() => Ok(()),
        Some(s) => Err(format!("{target} exited with {s}:\n{tail}")),
        None => Err(format!(
            "{target} did not finish within {TIME_LIMIT:?} (a hang):\n{tail}"
        )),
    }
}

fn is_known(target: &str, file: &Path) -> bool {
    let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("");
    KNOWN.iter().any(|&(t, f, _)| t == target && f == name)
}

/// Every seed and every crash not listed in [`KNOWN`] runs to completion.
#[test]
fn seeds_and_found_crashes_replay_cleanly() {
    let mut failures = Vec::new();
    for target in TARGETS {
        let seeds = files("corpus", target);
        assert!(!seeds.is_empty(), "fuzz/corpus/{target} holds no seed");
        let mut inputs = seeds;
        inputs.extend(
            files("crashes", target)
                .into_iter()
                .filter(|f| !is_known(target, f)),
        );
        if let Err(e) = replay(target, &inputs) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Every entry of [`KNOWN`] names a committed file.
#[test]
fn known_crashes_exist() {
    for &(target, name, _) in KNOWN {
        let p = fuzz_dir().join("crashes").join(target).join(name);
        assert!(p.is_file(), "KNOWN lists {}, which is missing", p.display());
    }
}

/// The seeds reach past the first checks of their boundary (a seed rejected at the door would
/// leave the fuzzer to find the format by itself).
#[test]
fn seeds_are_valid_inputs() {
    for f in files("corpus", "model_description") {
        let xml = std::fs::read_to_string(&f).unwrap();
        srths::importer::ModelDescription::parse(&xml, "seed")
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
    for f in files("corpus", "record") {
        let data = std::fs::read(&f).unwrap();
        let r = srths_fuzz::parse_record(&data).expect("a mode byte and UTF-8 text");
        r.unwrap_or_else(|e| panic!("{}: {e:#}", f.display()));
    }
    for f in files("corpus", "archive") {
        // Each seed gets as far as the binary: missing, or refused by the loader.
        let e = match srths::importer::Fmu::open(&f) {
            Ok(_) => panic!("{} opened (its binary is not an ELF file)", f.display()),
            Err(e) => e.to_string(),
        };
        assert!(
            e.contains("integrator.so"),
            "{}: stopped before the binary: {e}",
            f.display()
        );
    }
}
