//! Hand-written zip archives for tests (feature `craft`): stored entries with any name,
//! any Unix file type and any declared size, duplicates allowed, which is what a hostile
//! archive holds and what a zip writer refuses to write.

/// One entry of a crafted archive.
#[derive(Debug, Clone)]
pub struct RawEntry {
    pub name: String,
    pub data: Vec<u8>,
    /// The Unix mode, file type bits included (`0o100644` a regular file).
    pub unix_mode: u32,
    /// The uncompressed size the entry declares, if not `data.len()` (zip64 above 4 GiB).
    pub declared_size: Option<u64>,
}

impl RawEntry {
    /// A regular file.
    pub fn file(name: &str, data: &[u8]) -> Self {
        RawEntry {
            name: name.into(),
            data: data.into(),
            unix_mode: 0o100644,
            declared_size: None,
        }
    }

    /// A symbolic link to `target`.
    pub fn symlink(name: &str, target: &str) -> Self {
        RawEntry {
            unix_mode: 0o120777,
            ..Self::file(name, target.as_bytes())
        }
    }

    /// A FIFO.
    pub fn fifo(name: &str) -> Self {
        RawEntry {
            unix_mode: 0o010644,
            ..Self::file(name, b"")
        }
    }

    /// The same entry, declaring `size` unpacked bytes.
    pub fn declaring(mut self, size: u64) -> Self {
        self.declared_size = Some(size);
        self
    }
}

/// CRC-32 (IEEE) as zip stores it.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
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

/// The bytes of a zip archive holding `entries`, stored (not compressed).
pub fn raw_zip(entries: &[RawEntry]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    for e in entries {
        let offset = out.len() as u32;
        let crc = crc32(&e.data);
        let size = e.declared_size.unwrap_or(e.data.len() as u64);
        let (size32, extra) = if size >= u64::from(u32::MAX) {
            let mut extra = Vec::new();
            extra.extend_from_slice(&1u16.to_le_bytes());
            extra.extend_from_slice(&8u16.to_le_bytes());
            extra.extend_from_slice(&size.to_le_bytes());
            (u32::MAX, extra)
        } else {
            (size as u32, Vec::new())
        };
        let common = |h: &mut Vec<u8>| {
            h.extend_from_slice(&45u16.to_le_bytes()); // version needed (zip64)
            h.extend_from_slice(&0x0800u16.to_le_bytes()); // UTF-8 names
            h.extend_from_slice(&0u16.to_le_bytes()); // stored
            h.extend_from_slice(&0u32.to_le_bytes()); // time, date
            h.extend_from_slice(&crc.to_le_bytes());
            h.extend_from_slice(&(e.data.len() as u32).to_le_bytes());
            h.extend_from_slice(&size32.to_le_bytes());
            h.extend_from_slice(&(e.name.len() as u16).to_le_bytes());
            h.extend_from_slice(&(extra.len() as u16).to_le_bytes());
        };
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        common(&mut out);
        out.extend_from_slice(e.name.as_bytes());
        out.extend_from_slice(&extra);
        out.extend_from_slice(&e.data);

        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&((3u16 << 8) | 45).to_le_bytes()); // made by Unix
        common(&mut central);
        central.extend_from_slice(&0u16.to_le_bytes()); // comment
        central.extend_from_slice(&0u16.to_le_bytes()); // disk
        central.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
        central.extend_from_slice(&(e.unix_mode << 16).to_le_bytes());
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(e.name.as_bytes());
        central.extend_from_slice(&extra);
    }
    let start = out.len() as u32;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes()); // disks
    out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    out.extend_from_slice(&(central.len() as u32).to_le_bytes());
    out.extend_from_slice(&start.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out
}

/// Makes a FIFO at `path` (with `mkfifo`), for tests that a reader refuses one instead of
/// blocking on it.
pub fn fifo(path: &std::path::Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("running mkfifo");
    assert!(status.success(), "mkfifo {}", path.display());
}
