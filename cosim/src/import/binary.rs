//! What a platform binary is, from its first bytes: so that a binary built for another
//! machine is reported as such, not as the loader's "No such file or directory" (what
//! dlopen says when the ELF interpreter or class does not match).

use std::io::Read;
use std::path::Path;

/// The machine this master loads binaries for: (ELF `e_machine`, its name).
const HOST: (u16, &str) = if cfg!(target_arch = "aarch64") {
    (183, "AArch64")
} else {
    (62, "x86-64")
};

/// The name of the machine the master expects, for messages.
pub(crate) fn expected() -> &'static str {
    HOST.1
}

fn machine_name(machine: u16) -> String {
    match machine {
        3 => "i386".into(),
        8 => "MIPS".into(),
        20 => "PowerPC".into(),
        21 => "PowerPC64".into(),
        22 => "S390".into(),
        40 => "ARM".into(),
        62 => "x86-64".into(),
        183 => "AArch64".into(),
        243 => "RISC-V".into(),
        m => format!("machine {m}"),
    }
}

/// `Ok` for a 64-bit little-endian ELF shared object of the host machine, else what the
/// file is instead (`"ELF 64-bit AArch64 shared object"`, `"a Windows PE file"`, ...).
pub(crate) fn check_shared_object(path: &Path) -> Result<(), String> {
    let mut head = Vec::with_capacity(64);
    std::fs::File::open(path)
        .and_then(|f| f.take(64).read_to_end(&mut head))
        .map_err(|e| format!("an unreadable file: {e}"))?;
    if head.len() < 20 || &head[..4] != b"\x7fELF" {
        return Err(not_elf(&head));
    }
    let class = match head[4] {
        1 => "32-bit",
        2 => "64-bit",
        _ => "unknown-class",
    };
    let big_endian = head[5] == 2;
    let u16_at = |i: usize| {
        let b = [head[i], head[i + 1]];
        if big_endian {
            u16::from_be_bytes(b)
        } else {
            u16::from_le_bytes(b)
        }
    };
    let kind = match u16_at(16) {
        1 => "relocatable object",
        2 => "executable",
        3 => "shared object",
        4 => "core dump",
        _ => "file of unknown type",
    };
    let machine = u16_at(18);
    if class == "64-bit" && !big_endian && machine == HOST.0 && kind == "shared object" {
        return Ok(());
    }
    let order = if big_endian { " big-endian" } else { "" };
    Err(format!(
        "ELF {class}{order} {} {kind}",
        machine_name(machine)
    ))
}

fn not_elf(head: &[u8]) -> String {
    if head.starts_with(b"MZ") {
        return "a Windows PE file".into();
    }
    let macho: [[u8; 4]; 4] = [
        [0xfe, 0xed, 0xfa, 0xce],
        [0xfe, 0xed, 0xfa, 0xcf],
        [0xcf, 0xfa, 0xed, 0xfe],
        [0xca, 0xfe, 0xba, 0xbe],
    ];
    if head.len() >= 4 && macho.iter().any(|m| head[..4] == *m) {
        return "a macOS Mach-O file".into();
    }
    if head.is_empty() {
        return "an empty file".into();
    }
    let bytes: Vec<String> = head.iter().take(8).map(|b| format!("{b:02x}")).collect();
    format!(
        "no ELF header: the file starts with bytes {}",
        bytes.join(" ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn elf(class: u8, machine: u16, kind: u16) -> Vec<u8> {
        let mut h = vec![0u8; 64];
        h[..4].copy_from_slice(b"\x7fELF");
        h[4] = class;
        h[5] = 1;
        h[16..18].copy_from_slice(&kind.to_le_bytes());
        h[18..20].copy_from_slice(&machine.to_le_bytes());
        h
    }

    #[test]
    fn headers_say_what_a_binary_is() {
        let dir = tempfile::tempdir().unwrap();
        let check = |bytes: &[u8]| {
            let p = dir.path().join("x.so");
            std::fs::write(&p, bytes).unwrap();
            check_shared_object(&p)
        };
        assert_eq!(check(&elf(2, HOST.0, 3)), Ok(()));
        let (other, name) = if HOST.0 == 62 {
            (183, "AArch64")
        } else {
            (62, "x86-64")
        };
        assert_eq!(
            check(&elf(2, other, 3)).unwrap_err(),
            format!("ELF 64-bit {name} shared object")
        );
        assert_eq!(
            check(&elf(1, 3, 3)).unwrap_err(),
            "ELF 32-bit i386 shared object"
        );
        assert_eq!(
            check(&elf(2, HOST.0, 2)).unwrap_err(),
            format!("ELF 64-bit {} executable", HOST.1)
        );
        assert_eq!(check(b"MZ\x90\0rest").unwrap_err(), "a Windows PE file");
        assert_eq!(
            check(&[0xcf, 0xfa, 0xed, 0xfe, 7, 0, 0, 1]).unwrap_err(),
            "a macOS Mach-O file"
        );
        assert_eq!(
            check(b"#!/bin/sh\n").unwrap_err(),
            "no ELF header: the file starts with bytes 23 21 2f 62 69 6e 2f 73"
        );
    }
}
