//! Command-line errors that users meet first.

use std::process::Command;

#[test]
fn a_malformed_record_is_rejected_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("broken.txt");
    std::fs::write(&p, "# t a\n0.00 0.1\n0.02 0.2\n0.04 zero\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_srths"))
        .args(["run", "--backend", "rust", "--record"])
        .arg(&p)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("broken.txt") && err.contains("line 4") && err.contains("zero"),
        "{err}"
    );
}
