//! A small, bounds-checked look at an ELF shared object before it is handed to dlopen: the
//! loader maps every `PT_LOAD` segment and dies of SIGBUS on a segment past the end of the file,
//! and reports a binary for another machine as "No such file or directory" or "wrong ELF class".
//! Only the file header and the program headers are read (at most 64 + 65,535 × 56 bytes).

use std::fs::File;
use std::os::unix::fs::FileExt;

/// `EI_CLASS`: 32-bit objects.
const ELFCLASS32: u8 = 1;
/// `EI_CLASS`: 64-bit objects.
const ELFCLASS64: u8 = 2;
/// `EI_DATA`: little-endian.
const ELFDATA2LSB: u8 = 1;
/// `p_type` of a loadable segment.
const PT_LOAD: u32 = 1;

/// The class this process can load.
const HOST_CLASS: u8 = if cfg!(target_pointer_width = "64") {
    ELFCLASS64
} else {
    ELFCLASS32
};
/// The byte order this process can load.
const HOST_DATA: u8 = if cfg!(target_endian = "little") {
    ELFDATA2LSB
} else {
    2
};
/// `e_machine` of this process (None: an architecture this table does not know; not checked).
const HOST_MACHINE: Option<u16> = if cfg!(target_arch = "x86_64") {
    Some(62)
} else if cfg!(target_arch = "aarch64") {
    Some(183)
} else if cfg!(target_arch = "x86") {
    Some(3)
} else if cfg!(target_arch = "arm") {
    Some(40)
} else if cfg!(target_arch = "riscv64") {
    Some(243)
} else if cfg!(target_arch = "powerpc64") {
    Some(21)
} else if cfg!(target_arch = "s390x") {
    Some(22)
} else if cfg!(target_arch = "loongarch64") {
    Some(258)
} else {
    None
};

/// The name of an `e_machine` value.
fn machine_name(machine: u16) -> String {
    let name = match machine {
        2 => "SPARC",
        3 => "x86",
        8 => "MIPS",
        20 => "PowerPC",
        21 => "PowerPC64",
        22 => "S/390",
        40 => "ARM",
        43 => "SPARC V9",
        50 => "IA-64",
        62 => "x86-64",
        183 => "AArch64",
        243 => "RISC-V",
        258 => "LoongArch",
        _ => return format!("machine {machine:#x}"),
    };
    name.to_owned()
}

/// "64-bit x86-64", "32-bit big-endian ARM", ...
fn describe(class: u8, data: u8, machine: u16) -> String {
    let bits = if class == ELFCLASS64 { 64 } else { 32 };
    let order = if data == ELFDATA2LSB {
        ""
    } else {
        " big-endian"
    };
    format!("{bits}-bit{order} {}", machine_name(machine))
}

/// Fields of an ELF file in its byte order, out-of-range reads refused.
struct Reader<'a> {
    bytes: &'a [u8],
    little: bool,
}

impl Reader<'_> {
    fn take<const N: usize>(&self, at: usize) -> [u8; N] {
        let mut b = [0u8; N];
        b.copy_from_slice(&self.bytes[at..at + N]);
        if !self.little {
            b.reverse();
        }
        b
    }
    fn u16(&self, at: usize) -> u16 {
        u16::from_le_bytes(self.take(at))
    }
    fn u32(&self, at: usize) -> u32 {
        u32::from_le_bytes(self.take(at))
    }
    /// A 32-bit field in a 32-bit object, a 64-bit one in a 64-bit object.
    fn word(&self, wide: bool, at: usize) -> u64 {
        if wide {
            u64::from_le_bytes(self.take(at))
        } else {
            u64::from(self.u32(at))
        }
    }
}

/// Checks that `file` is an ELF object of this host's class, byte order and machine whose
/// program headers and `PT_LOAD` segments lie inside the file; the error says what is wrong.
pub fn check(file: &File) -> Result<(), String> {
    let size = file
        .metadata()
        .map_err(|e| format!("cannot read its size: {e}"))?
        .len();
    let mut header = [0u8; 64];
    let head = usize::try_from(size.min(64)).unwrap_or(64);
    file.read_exact_at(&mut header[..head], 0)
        .map_err(|e| format!("cannot read its ELF header: {e}"))?;
    if head < 4 || header[..4] != *b"\x7fELF" {
        let start: Vec<String> = header[..head.min(4)]
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        return Err(format!(
            "not an ELF file (it starts with {})",
            if start.is_empty() {
                "nothing: it is empty".to_owned()
            } else {
                start.join(" ")
            }
        ));
    }
    let (class, data) = (header[4], header.get(5).copied().unwrap_or(0));
    if head < 6 || !matches!(class, ELFCLASS32 | ELFCLASS64) || !matches!(data, 1 | 2) {
        return Err(format!(
            "an ELF file of unknown class {class} or byte order {data}"
        ));
    }
    let wide = class == ELFCLASS64;
    let (header_size, entry_size) = if wide { (64, 56) } else { (52, 32) };
    if head < header_size {
        return Err(format!(
            "truncated ELF file: {size} bytes, shorter than its {header_size}-byte header"
        ));
    }
    let r = Reader {
        bytes: &header,
        little: data == ELFDATA2LSB,
    };
    let machine = r.u16(18);
    if class != HOST_CLASS || data != HOST_DATA || HOST_MACHINE.is_some_and(|m| m != machine) {
        let host = describe(HOST_CLASS, HOST_DATA, HOST_MACHINE.unwrap_or(machine));
        return Err(format!(
            "an ELF {} binary; this host needs ELF {host}",
            describe(class, data, machine)
        ));
    }
    let (phoff, phentsize, phnum) = if wide {
        (r.word(true, 32), r.u16(54), r.u16(56))
    } else {
        (r.word(false, 28), r.u16(42), r.u16(44))
    };
    if phnum == 0 {
        return Ok(());
    }
    if usize::from(phentsize) != entry_size {
        return Err(format!(
            "malformed ELF file: program headers of {phentsize} bytes, not {entry_size}"
        ));
    }
    let table = u64::from(phnum) * u64::from(phentsize);
    let end = phoff
        .checked_add(table)
        .filter(|&e| e <= size)
        .ok_or_else(|| {
            format!(
                "truncated ELF file: the program headers cover bytes {phoff}..{}, the file has \
             {size} bytes",
                phoff.saturating_add(table)
            )
        })?;
    let mut headers = vec![0u8; usize::try_from(end - phoff).map_err(|e| e.to_string())?];
    file.read_exact_at(&mut headers, phoff)
        .map_err(|e| format!("cannot read its program headers: {e}"))?;
    let r = Reader {
        bytes: &headers,
        little: data == ELFDATA2LSB,
    };
    for index in 0..usize::from(phnum) {
        let at = index * entry_size;
        if r.u32(at) != PT_LOAD {
            continue;
        }
        let (offset, file_size) = if wide {
            (r.word(true, at + 8), r.word(true, at + 32))
        } else {
            (r.word(false, at + 4), r.word(false, at + 16))
        };
        if offset.checked_add(file_size).is_none_or(|e| e > size) {
            return Err(format!(
                "truncated ELF file: PT_LOAD segment {index} covers bytes {offset}..{}, the file \
                 has {size} bytes",
                offset.saturating_add(file_size)
            ));
        }
    }
    Ok(())
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::check;
    use std::io::Write;

    /// `check` on a file holding `bytes`.
    fn checked(bytes: &[u8]) -> Result<(), String> {
        let mut file = tempfile::tempfile().unwrap();
        file.write_all(bytes).unwrap();
        check(&file)
    }

    /// A 64-bit little-endian x86-64 header with `phnum` program headers at `phoff`.
    fn header(phoff: u64, phnum: u16) -> Vec<u8> {
        let mut h = vec![0x7f, b'E', b'L', b'F', 2, 1, 1, 0];
        h.resize(64, 0);
        h[18..20].copy_from_slice(&62u16.to_le_bytes());
        h[32..40].copy_from_slice(&phoff.to_le_bytes());
        h[54..56].copy_from_slice(&56u16.to_le_bytes());
        h[56..58].copy_from_slice(&phnum.to_le_bytes());
        h
    }

    #[test]
    fn short_empty_and_foreign_files_are_named() {
        assert_eq!(
            checked(b"").unwrap_err(),
            "not an ELF file (it starts with nothing: it is empty)"
        );
        assert_eq!(
            checked(b"\x7fELF\x02\x01").unwrap_err(),
            "truncated ELF file: 6 bytes, shorter than its 64-byte header"
        );
        let mut big_endian = header(0, 0);
        big_endian[5] = 2;
        big_endian[18..20].copy_from_slice(&21u16.to_be_bytes());
        assert_eq!(
            checked(&big_endian).unwrap_err(),
            "an ELF 64-bit big-endian PowerPC64 binary; this host needs ELF 64-bit x86-64"
        );
        let mut unknown = header(0, 0);
        unknown[18..20].copy_from_slice(&0x1234u16.to_le_bytes());
        assert_eq!(
            checked(&unknown).unwrap_err(),
            "an ELF 64-bit machine 0x1234 binary; this host needs ELF 64-bit x86-64"
        );
    }

    #[test]
    fn program_headers_must_lie_inside_the_file() {
        assert_eq!(checked(&header(64, 0)), Ok(()));
        assert_eq!(
            checked(&header(64, 2)).unwrap_err(),
            "truncated ELF file: the program headers cover bytes 64..176, the file has 64 bytes"
        );
        assert_eq!(
            checked(&header(u64::MAX, 1)).unwrap_err(),
            format!(
                "truncated ELF file: the program headers cover bytes {}..{}, the file has 64 \
                 bytes",
                u64::MAX,
                u64::MAX
            )
        );
    }
}
