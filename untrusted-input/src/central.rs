//! The names the archive's central directory lists, read by this crate itself: the zip
//! library keeps entries in a map by name, so of two entries with the same name it shows
//! one, and a duplicate (an archive meaning two things to two tools) would pass unseen.

use std::io::{Read, Seek, SeekFrom};

const EOCD: u32 = 0x0605_4b50;
const ZIP64_LOCATOR: u32 = 0x0706_4b50;
const ZIP64_EOCD: u32 = 0x0606_4b50;
const CENTRAL: u32 = 0x0201_4b50;

fn u16_at(b: &[u8], i: usize) -> u16 {
    u16::from_le_bytes([b[i], b[i + 1]])
}

fn u32_at(b: &[u8], i: usize) -> u32 {
    u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]])
}

fn u64_at(b: &[u8], i: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[i..i + 8]);
    u64::from_le_bytes(a)
}

fn read_at<R: Read + Seek>(r: &mut R, at: u64, len: usize) -> std::io::Result<Vec<u8>> {
    r.seek(SeekFrom::Start(at))?;
    let mut buf = vec![0u8; len];
    r.read_exact(&mut buf)?;
    Ok(buf)
}

/// The raw names of the central directory's entries, in order; at most `max_entries`
/// (more is an error before any is read). `len` is the archive's size.
pub(crate) fn listed_names<R: Read + Seek>(
    r: &mut R,
    len: u64,
    max_entries: u64,
) -> Result<Vec<Vec<u8>>, String> {
    let io = |e: std::io::Error| e.to_string();
    // The end record is in the last 22 + 65535 (comment) bytes.
    let tail_len = len.min(22 + 65535);
    let tail = read_at(r, len - tail_len, tail_len as usize).map_err(io)?;
    let at = (0..tail.len().saturating_sub(21))
        .rev()
        .find(|&i| u32_at(&tail, i) == EOCD)
        .ok_or("no end of central directory record")?;
    let eocd_pos = len - tail_len + at as u64;
    let mut count = u64::from(u16_at(&tail, at + 10));
    let mut size = u64::from(u32_at(&tail, at + 12));
    let mut offset = u64::from(u32_at(&tail, at + 16));
    if (count == 0xFFFF || size == 0xFFFF_FFFF || offset == 0xFFFF_FFFF) && eocd_pos >= 20 {
        let locator = read_at(r, eocd_pos - 20, 20).map_err(io)?;
        if u32_at(&locator, 0) == ZIP64_LOCATOR {
            let record = read_at(r, u64_at(&locator, 8), 56).map_err(io)?;
            if u32_at(&record, 0) != ZIP64_EOCD {
                return Err("a broken zip64 end record".into());
            }
            count = u64_at(&record, 32);
            size = u64_at(&record, 40);
            offset = u64_at(&record, 48);
        }
    }
    if count > max_entries {
        return Err(format!("{count} entries"));
    }
    // Data prepended to the archive shifts every offset (what zip tools detect too).
    let start = if read_at(r, offset, 4).is_ok_and(|b| u32_at(&b, 0) == CENTRAL) {
        offset
    } else {
        eocd_pos
            .checked_sub(size)
            .ok_or("a central directory larger than the archive")?
    };
    r.seek(SeekFrom::Start(start)).map_err(io)?;
    let mut names = Vec::with_capacity(count as usize);
    let mut header = [0u8; 46];
    for _ in 0..count {
        r.read_exact(&mut header).map_err(io)?;
        if u32_at(&header, 0) != CENTRAL {
            return Err("a broken central directory".into());
        }
        let name_len = u16_at(&header, 28) as usize;
        let skip = i64::from(u16_at(&header, 30)) + i64::from(u16_at(&header, 32));
        let mut name = vec![0u8; name_len];
        r.read_exact(&mut name).map_err(io)?;
        r.seek(SeekFrom::Current(skip)).map_err(io)?;
        names.push(name);
    }
    Ok(names)
}
