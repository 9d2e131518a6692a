//! Hostile FMU archives (issue 12, items 1, 2, 11 and 14): each is built here, opened by the
//! importer in a child process under a memory cap (RLIMIT_AS, so that an allocation of the size
//! an archive declares would fail instead of succeeding on a large machine) with its own empty
//! TMPDIR, and must fail with exactly the expected message, leave no unpack folder behind, and
//! neither crash, block nor eat memory.
//!
//! The test re-runs its own binary (`--exact hostile_archives_are_refused`) with
//! `SRTHS_HOSTILE_CASE` set: in that child it opens the one case's archive and prints the error
//! chain after a `RESULT:` marker.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use srths_fmi_import::{ArchiveLimits, Fmu, UnpackedFmu};

/// The environment variable that makes the test binary a child running one case.
const CASE_VAR: &str = "SRTHS_HOSTILE_CASE";
/// The environment variable that passes the archive to the child.
const ARCHIVE_VAR: &str = "SRTHS_HOSTILE_ARCHIVE";
/// Address-space cap of the child (bytes): far below any declared size below, far above what
/// opening a real FMU needs.
const MEMORY_CAP: u64 = 512 << 20;
/// A child that has not answered after this long is blocked (e.g. reading /dev/stdin).
const TIMEOUT: Duration = Duration::from_secs(20);
/// The small caps of the cases that test the total-size cap without writing 1 GiB.
const SMALL: ArchiveLimits = ArchiveLimits {
    max_unpacked_bytes: 1 << 20,
    ..ArchiveLimits::DEFAULT
};

const S_IFMT: u32 = 0o170000;
const S_IFREG: u32 = 0o100000;
const S_IFDIR: u32 = 0o040000;
const S_IFLNK: u32 = 0o120000;
const S_IFCHR: u32 = 0o020000;
const S_IFBLK: u32 = 0o060000;
const S_IFIFO: u32 = 0o010000;
const S_IFSOCK: u32 = 0o140000;

/// A model description just sufficient for the importer (model identifier "integrator", the
/// name of the compiled test binary).
const DESCRIPTION: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="hostile" guid="{hostile}">
  <CoSimulation modelIdentifier="integrator"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="30" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
"#;

const BINARY: &str = "binaries/linux64/integrator.so";

/// One entry of a hand-made (stored) archive.
struct Entry {
    name: String,
    /// st_mode: file type and permissions, as in a zip's external attributes (Unix).
    mode: u32,
    data: Vec<u8>,
    /// The uncompressed size written into the central directory (default: the real one).
    declared_size: Option<u64>,
}

fn file(name: &str, data: &[u8]) -> Entry {
    Entry {
        name: name.to_owned(),
        mode: S_IFREG | 0o644,
        data: data.to_vec(),
        declared_size: None,
    }
}

fn link(name: &str, target: &str) -> Entry {
    Entry {
        mode: S_IFLNK | 0o777,
        ..file(name, target.as_bytes())
    }
}

fn typed(name: &str, mode: u32) -> Entry {
    Entry {
        mode,
        ..file(name, b"")
    }
}

/// CRC-32 (IEEE), bitwise: the test's archives are small.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &byte in data {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// Writes a stored zip archive by hand, so that entry types and declared sizes can be anything
/// (a declared size of 4 GiB or more goes into a Zip64 extra field).
fn write_raw(path: &Path, entries: &[Entry]) {
    let mut out = Vec::new();
    let mut central = Vec::new();
    for e in entries {
        let offset = out.len() as u32;
        let crc = crc32(&e.data);
        let size = e.data.len() as u32;
        let name = e.name.as_bytes();
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        out.extend_from_slice(&20u16.to_le_bytes()); // version needed
        out.extend_from_slice(&0u16.to_le_bytes()); // flags
        out.extend_from_slice(&0u16.to_le_bytes()); // stored
        out.extend_from_slice(&0u16.to_le_bytes()); // time
        out.extend_from_slice(&33u16.to_le_bytes()); // 1980-01-01
        out.extend_from_slice(&crc.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&(name.len() as u16).to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(name);
        out.extend_from_slice(&e.data);

        let declared = e.declared_size.unwrap_or(e.data.len() as u64);
        let zip64 = declared >= 0xFFFF_FFFF;
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&((3u16 << 8) | 45).to_le_bytes()); // made by: Unix
        central.extend_from_slice(&(if zip64 { 45u16 } else { 20 }).to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&33u16.to_le_bytes());
        central.extend_from_slice(&crc.to_le_bytes());
        central.extend_from_slice(&size.to_le_bytes());
        let small = if zip64 { 0xFFFF_FFFF } else { declared as u32 };
        central.extend_from_slice(&small.to_le_bytes());
        central.extend_from_slice(&(name.len() as u16).to_le_bytes());
        central.extend_from_slice(&(if zip64 { 12u16 } else { 0 }).to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes()); // comment
        central.extend_from_slice(&0u16.to_le_bytes()); // disk
        central.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
        central.extend_from_slice(&(e.mode << 16).to_le_bytes());
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name);
        if zip64 {
            central.extend_from_slice(&1u16.to_le_bytes());
            central.extend_from_slice(&8u16.to_le_bytes());
            central.extend_from_slice(&declared.to_le_bytes());
        }
    }
    let central_offset = out.len() as u32;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    out.extend_from_slice(&(central.len() as u32).to_le_bytes());
    out.extend_from_slice(&central_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    std::fs::write(path, out).unwrap();
}

/// Writes an empty archive whose Zip64 end of central directory declares 2^40 entries and a
/// central directory at 2^41 (neither exists): the zip crate must refuse it before it reserves
/// room for the declared entries.
fn write_zip64_count(path: &Path) {
    let mut out = Vec::new();
    out.extend_from_slice(&0x0606_4b50u32.to_le_bytes());
    out.extend_from_slice(&44u64.to_le_bytes());
    out.extend_from_slice(&45u16.to_le_bytes());
    out.extend_from_slice(&45u16.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&(1u64 << 40).to_le_bytes());
    out.extend_from_slice(&(1u64 << 40).to_le_bytes());
    out.extend_from_slice(&0u64.to_le_bytes());
    out.extend_from_slice(&(1u64 << 41).to_le_bytes());
    out.extend_from_slice(&0x0706_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&0u64.to_le_bytes());
    out.extend_from_slice(&1u32.to_le_bytes());
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&0xFFFFu16.to_le_bytes());
    out.extend_from_slice(&0xFFFFu16.to_le_bytes());
    out.extend_from_slice(&0xFFFF_FFFFu32.to_le_bytes());
    out.extend_from_slice(&0xFFFF_FFFFu32.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    std::fs::write(path, out).unwrap();
}

/// Writes a deflated archive holding the model description and `count` bytes of zeros named
/// `name` (a compression bomb: about 1000 to 1).
fn write_bomb(path: &Path, name: &str, count: usize) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(count as u64 >= 0xFFFF_FFFF);
    if name != "modelDescription.xml" {
        zip.start_file("modelDescription.xml", options).unwrap();
        zip.write_all(DESCRIPTION.as_bytes()).unwrap();
    }
    zip.start_file(name, options).unwrap();
    let chunk = vec![0u8; 1 << 20];
    let mut left = count;
    while left > 0 {
        let n = left.min(chunk.len());
        zip.write_all(&chunk[..n]).unwrap();
        left -= n;
    }
    zip.finish().unwrap();
}

/// The compiled test binary (build.rs puts it in OUT_DIR).
fn test_binary() -> Vec<u8> {
    std::fs::read(Path::new(env!("SRTHS_IMPORTER_TEST_BINARIES")).join("integrator.so")).unwrap()
}

/// An ELF file header of `class` (1: 32-bit, 2: 64-bit), little-endian, machine `machine`, type
/// ET_DYN, followed by one PT_LOAD program header covering bytes 0..`load_size` of the file.
fn elf(class: u8, machine: u16, load_size: u64) -> Vec<u8> {
    let wide = class == 2;
    let (header_size, phentsize) = if wide { (64u16, 56u16) } else { (52, 32) };
    let mut h = vec![0x7f, b'E', b'L', b'F', class, 1, 1, 0];
    h.resize(16, 0);
    h.extend_from_slice(&3u16.to_le_bytes()); // ET_DYN
    h.extend_from_slice(&machine.to_le_bytes());
    h.extend_from_slice(&1u32.to_le_bytes()); // EV_CURRENT
    let word = |h: &mut Vec<u8>, v: u64| {
        if wide {
            h.extend_from_slice(&v.to_le_bytes());
        } else {
            h.extend_from_slice(&(v as u32).to_le_bytes());
        }
    };
    word(&mut h, 0); // e_entry
    word(&mut h, u64::from(header_size)); // e_phoff
    word(&mut h, 0); // e_shoff
    h.extend_from_slice(&0u32.to_le_bytes()); // e_flags
    h.extend_from_slice(&header_size.to_le_bytes());
    h.extend_from_slice(&phentsize.to_le_bytes());
    h.extend_from_slice(&1u16.to_le_bytes()); // e_phnum
    h.extend_from_slice(&[0; 6]); // e_shentsize, e_shnum, e_shstrndx
    assert_eq!(h.len(), usize::from(header_size));
    h.extend_from_slice(&1u32.to_le_bytes()); // PT_LOAD
    if wide {
        h.extend_from_slice(&5u32.to_le_bytes()); // p_flags
        word(&mut h, 0); // p_offset
        word(&mut h, 0); // p_vaddr
        word(&mut h, 0); // p_paddr
        word(&mut h, load_size); // p_filesz
        word(&mut h, load_size); // p_memsz
        word(&mut h, 4096); // p_align
    } else {
        word(&mut h, 0); // p_offset
        word(&mut h, 0); // p_vaddr
        word(&mut h, 0); // p_paddr
        word(&mut h, load_size); // p_filesz
        word(&mut h, load_size); // p_memsz
        h.extend_from_slice(&5u32.to_le_bytes()); // p_flags
        word(&mut h, 4096); // p_align
    }
    h
}

/// An FMU with the model description and `binary` as its Linux binary.
fn with_binary(binary: Vec<u8>) -> Vec<Entry> {
    vec![
        file("modelDescription.xml", DESCRIPTION.as_bytes()),
        file(BINARY, &binary),
    ]
}

/// One hostile (or, for "valid", harmless) archive and what opening it must say. In `expected`,
/// `{fmu}` stands for the archive's path, `{unpacked}` for the unpack folder and `*` for any
/// text.
struct Case {
    name: String,
    build: Box<dyn Fn(&Path)>,
    /// None: the archive opens (and the FMU is dropped again).
    expected: Option<String>,
}

fn case(name: &str, build: impl Fn(&Path) + 'static, expected: &str) -> Case {
    Case {
        name: name.to_owned(),
        build: Box::new(build),
        expected: Some(expected.to_owned()),
    }
}

/// The message for an entry of a refused type.
fn not_a_file(entry: &str, what: &str) -> String {
    format!(
        "FMU {{fmu}}: archive entry \"{entry}\" is {what}; an FMU archive may hold only regular \
         files and folders"
    )
}

/// The model description and a 1 MiB file.
fn with_big_file(path: &Path) {
    write_raw(
        path,
        &[
            file("modelDescription.xml", DESCRIPTION.as_bytes()),
            file("resources/big.bin", &vec![7; 1 << 20]),
        ],
    )
}

const LEAVES: &str = "the path leaves the FMU's folder (absolute, or \"..\" past the top)";
const CANNOT_LOAD: &str = "FMU {fmu}: cannot load {unpacked}/binaries/linux64/integrator.so";
const TOTAL_CAP: &str =
    "the archive unpacks to more than the cap of 1048576 bytes (see docs/security.md)";

fn cases() -> Vec<Case> {
    let mut cases = vec![
        Case {
            name: "valid".to_owned(),
            build: Box::new(|p| write_raw(p, &with_binary(test_binary()))),
            expected: None,
        },
        case(
            "symlink declaring 2^62 bytes",
            |p| {
                let mut e = link("resources/data", "/etc/passwd");
                e.declared_size = Some(1 << 62);
                write_raw(
                    p,
                    &[file("modelDescription.xml", DESCRIPTION.as_bytes()), e],
                );
            },
            &not_a_file("resources/data", "a symbolic link"),
        ),
    ];
    for target in ["/dev/stdin", "/dev/zero", "/etc/passwd"] {
        cases.push(case(
            &format!("modelDescription.xml linked to {target}"),
            move |p| write_raw(p, &[link("modelDescription.xml", target)]),
            &not_a_file("modelDescription.xml", "a symbolic link"),
        ));
    }
    cases.push(case(
        "binary linked to a host library",
        |p| {
            write_raw(
                p,
                &[
                    file("modelDescription.xml", DESCRIPTION.as_bytes()),
                    link(BINARY, "/lib/x86_64-linux-gnu/libc.so.6"),
                ],
            )
        },
        &not_a_file(BINARY, "a symbolic link"),
    ));
    for (entry, mode, what) in [
        ("resources/tty", S_IFCHR | 0o666, "a character device"),
        ("resources/sda", S_IFBLK | 0o660, "a block device"),
        ("resources/pipe", S_IFIFO | 0o644, "a FIFO"),
        ("resources/socket", S_IFSOCK | 0o755, "a socket"),
    ] {
        cases.push(case(
            what,
            move |p| write_raw(p, &[typed(entry, mode)]),
            &not_a_file(entry, what),
        ));
    }
    cases.extend([
        case(
            "Zip64 end record declaring 2^40 entries",
            write_zip64_count,
            "FMU {fmu}: not a valid FMU archive: invalid Zip archive: Invalid EOCD64: \
             inconsistent number of files",
        ),
        case(
            "unknown file type",
            |p| write_raw(p, &[typed("resources/odd", S_IFMT | 0o644)]),
            "FMU {fmu}: archive entry \"resources/odd\" has an unknown file type (mode \
             0o170644); an FMU archive may hold only regular files and folders",
        ),
        case(
            "folder type without a trailing slash",
            |p| write_raw(p, &[typed("resources/data", S_IFDIR | 0o755)]),
            "FMU {fmu}: archive entry \"resources/data\" is marked as a folder but its name does \
             not end in \"/\"",
        ),
        case(
            "folder holding data",
            |p| write_raw(p, &[file("resources/data/", b"x")]),
            "FMU {fmu}: archive entry \"resources/data/\" is a folder (its name ends in \"/\") \
             but holds data",
        ),
        case(
            "too many entries",
            |p| {
                let entries: Vec<Entry> = (0..=ArchiveLimits::DEFAULT.max_entries)
                    .map(|i| file(&format!("resources/{i}"), b""))
                    .collect();
                write_raw(p, &entries);
            },
            "FMU {fmu}: the archive has 10001 entries, more than the cap of 10000 (see \
             docs/security.md)",
        ),
        case(
            "entry beyond the total cap",
            with_big_file,
            &format!("FMU {{fmu}}: archive entry \"resources/big.bin\": {TOTAL_CAP}"),
        ),
        case(
            "compression bomb (64 MiB of zeros in 64 KiB)",
            |p| write_bomb(p, "resources/zeros.bin", 64 << 20),
            &format!("FMU {{fmu}}: archive entry \"resources/zeros.bin\": {TOTAL_CAP}"),
        ),
        case(
            "oversized modelDescription.xml (a bomb)",
            |p| write_bomb(p, "modelDescription.xml", (16 << 20) + 1),
            "FMU {fmu}: archive entry \"modelDescription.xml\": larger than the cap of 16777216 \
             bytes on modelDescription.xml (see docs/security.md)",
        ),
        case(
            "write error (RLIMIT_FSIZE)",
            with_big_file,
            "FMU {fmu}: cannot write {unpacked}/resources/big.bin: File too large (os error 27)",
        ),
        case(
            "zip slip",
            |p| write_raw(p, &[file("resources/../../evil.txt", b"x")]),
            &format!("FMU {{fmu}}: archive entry \"resources/../../evil.txt\": {LEAVES}"),
        ),
        case(
            "absolute path",
            |p| write_raw(p, &[file("/tmp/srths-evil.txt", b"x")]),
            &format!("FMU {{fmu}}: archive entry \"/tmp/srths-evil.txt\": {LEAVES}"),
        ),
        case(
            "truncated ELF",
            |p| write_raw(p, &with_binary(elf(2, 62, 8192))),
            &format!(
                "{CANNOT_LOAD}: truncated ELF file: PT_LOAD segment 0 covers bytes 0..8192, the \
                 file has 120 bytes"
            ),
        ),
        case(
            "truncated real binary",
            |p| {
                let mut binary = test_binary();
                binary.truncate(4096);
                write_raw(p, &with_binary(binary));
            },
            &format!(
                "{CANNOT_LOAD}: truncated ELF file: PT_LOAD segment *, the file has 4096 bytes"
            ),
        ),
        case(
            "not an ELF file",
            |p| write_raw(p, &with_binary(b"#!/bin/sh\necho hello\n".to_vec())),
            &format!("{CANNOT_LOAD}: not an ELF file (it starts with 23 21 2f 62)"),
        ),
    ]);
    // The expected message names this host's machine.
    if cfg!(target_arch = "x86_64") {
        cases.push(case(
            "foreign ELF (32-bit ARM)",
            |p| write_raw(p, &with_binary(elf(1, 40, 84))),
            &format!("{CANNOT_LOAD}: an ELF 32-bit ARM binary; this host needs ELF 64-bit x86-64"),
        ));
    }
    cases
}

/// The error chain of a failed open, as the srths binary prints it (`{:#}`).
fn open(case: &str, archive: &Path) -> Option<String> {
    let result = if case.contains("total cap") || case.contains("bomb (64") {
        UnpackedFmu::unpack_with_limits(archive, &SMALL).and_then(|u| u.load())
    } else {
        Fmu::open(archive)
    };
    result
        .err()
        .map(|e| format!("{:#}", anyhow::Error::from(e)))
}

/// In the child: caps the address space, opens the archive, prints the outcome.
fn run_child(case: &str) {
    let limit = libc::rlimit {
        rlim_cur: MEMORY_CAP,
        rlim_max: MEMORY_CAP,
    };
    // SAFETY: a plain system call on a valid struct.
    assert_eq!(unsafe { libc::setrlimit(libc::RLIMIT_AS, &limit) }, 0);
    if case.contains("RLIMIT_FSIZE") {
        // Writes past 64 KiB fail with EFBIG (as they would with ENOSPC on a full disk) instead
        // of raising SIGXFSZ.
        let limit = libc::rlimit {
            rlim_cur: 64 << 10,
            rlim_max: 64 << 10,
        };
        // SAFETY: plain system calls; SIG_IGN is a valid disposition for SIGXFSZ.
        unsafe {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            assert_eq!(libc::setrlimit(libc::RLIMIT_FSIZE, &limit), 0);
        }
    }
    let archive = PathBuf::from(std::env::var_os(ARCHIVE_VAR).unwrap());
    let outcome = open(case, &archive).unwrap_or_else(|| "ok".to_owned());
    println!("\nRESULT:{}", outcome.replace('\n', "\\n"));
}

/// Whether `text` equals `pattern`, where each `*` in `pattern` stands for any text.
fn matches(pattern: &str, text: &str) -> bool {
    let mut parts = pattern.split('*');
    let first = parts.next().unwrap_or("");
    let Some(mut rest) = text.strip_prefix(first) else {
        return false;
    };
    let parts: Vec<&str> = parts.collect();
    for (k, part) in parts.iter().enumerate() {
        if k + 1 == parts.len() {
            return rest.ends_with(part);
        }
        match rest.find(part) {
            Some(at) => rest = &rest[at + part.len()..],
            None => return false,
        }
    }
    rest.is_empty()
}

/// Replaces the unpack folder (`<tmp>/srths-fmu-<pid>-<random>`) in `text` by `{unpacked}`.
fn mask_folder(text: &str, tmp: &Path) -> String {
    let prefix = format!("{}/srths-fmu-", tmp.display());
    match text.find(&prefix) {
        Some(at) => {
            let tail = &text[at + prefix.len()..];
            let end = tail.find('/').unwrap_or(tail.len());
            format!("{}{{unpacked}}{}", &text[..at], &tail[end..])
        }
        None => text.to_owned(),
    }
}

/// Runs one case in a child process; the mismatch (or crash, hang, leak) as text.
fn run_case(case: &Case, root: &Path, index: usize) -> Result<(), String> {
    let archive = root.join(format!("case{index}.fmu"));
    (case.build)(&archive);
    let tmp = root.join(format!("tmp{index}"));
    std::fs::create_dir(&tmp).unwrap();
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "hostile_archives_are_refused", "--nocapture"])
        .args(["--test-threads", "1"])
        .env(CASE_VAR, &case.name)
        .env(ARCHIVE_VAR, &archive)
        .env("TMPDIR", &tmp)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The child's stdin stays open and silent: reading it blocks, as a terminal would.
    let stdin = child.stdin.take();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > TIMEOUT {
            child.kill().unwrap();
            child.wait().unwrap();
            return Err(format!("no answer after {TIMEOUT:?} (blocked)"));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    drop(stdin);
    let output = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let Some(result) = stdout
        .lines()
        .find_map(|l| l.split_once("RESULT:").map(|(_, r)| r))
    else {
        return Err(format!(
            "the child ended with {} and no result; stderr: {}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        ));
    };
    let leftovers: Vec<String> = std::fs::read_dir(&tmp)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let fmu = archive.display().to_string();
    let got = mask_folder(result, &tmp);
    let expected = case
        .expected
        .as_ref()
        .map(|e| e.replace("{fmu}", &fmu))
        .unwrap_or_else(|| "ok".to_owned());
    if !matches(&expected, &got) {
        return Err(format!("got      {got}\n    expected {expected}"));
    }
    if !leftovers.is_empty() {
        return Err(format!("left behind in TMPDIR: {leftovers:?}"));
    }
    Ok(())
}

#[test]
fn hostile_archives_are_refused() {
    if let Ok(case) = std::env::var(CASE_VAR) {
        return run_child(&case);
    }
    let root = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    let cases = cases();
    for (index, case) in cases.iter().enumerate() {
        if let Err(why) = run_case(case, root.path(), index) {
            failures.push(format!("{}: {why}", case.name));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
