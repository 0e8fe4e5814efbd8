//! Identification data as a MATLAB MAT file in the classic format (v5, v6, v7; compressed
//! or not): vectors `t`, `u`, `y` (names as in [`DataSpec`]), row or column, double or
//! single, as PGNN-Toolbox's `IOData` file.
//!
//! The values are decoded by the `matfile` crate. Before it sees a variable, this module
//! walks the file's top-level elements itself, for three things that crate does not do: each
//! variable's class, size and name are read from its first bytes (a compressed one inflated
//! only that far), so that a struct, a sparse, complex or integer array, or a matrix is
//! refused by name and variables not asked for are never inflated; a compressed variable is
//! inflated with flate2 only up to the size its element count needs (a zlib bomb stops
//! there); and only the uncompressed variable, after a copy of the file's header, is handed
//! to `matfile` (which would otherwise inflate without a bound and print to the terminal).

use std::io::Read;
use std::path::Path;

use pgnn_physics::identification::IoData;

use crate::error::LoopError;

use super::columns::{self, Column, Rows, Time};
use super::{DataSpec, MAX_SAMPLES};

const HEADER: usize = 128;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
/// How much of a variable is read (or inflated) to learn its class, size and name.
const PEEK: usize = 512;
/// The bytes a variable's element may hold beyond its values (tag, flags, dimensions, name,
/// padding).
const SLACK: u64 = 1024;

/// Whether `prefix` starts with a MAT v5 header: version 0x0100 and the byte-order mark.
pub fn is_mat5(prefix: &[u8]) -> bool {
    if prefix.len() < HEADER {
        return false;
    }
    match &prefix[126..128] {
        b"IM" => prefix[124..126] == [0x00, 0x01],
        b"MI" => prefix[124..126] == [0x01, 0x00],
        _ => false,
    }
}

/// The class names of MATLAB's array classes (mxClassID).
fn class_name(class: u8) -> &'static str {
    match class {
        1 => "a cell array",
        2 => "a struct",
        3 => "an object",
        4 => "a char array",
        5 => "sparse",
        6 => "double",
        7 => "single",
        8 => "int8",
        9 => "uint8",
        10 => "int16",
        11 => "uint16",
        12 => "int32",
        13 => "uint32",
        14 => "int64",
        15 => "uint64",
        16 => "a function handle",
        17 => "opaque (a MATLAB object)",
        _ => "of an unknown class",
    }
}

/// What the first bytes of a variable tell.
#[derive(Debug)]
struct Info {
    name: String,
    class: u8,
    complex: bool,
    logical: bool,
    dims: Vec<i64>,
    /// The byte count the miMATRIX tag declares.
    declared: u64,
}

/// A top-level element: its data and whether it is compressed.
struct Element<'a> {
    body: &'a [u8],
    compressed: bool,
    offset: usize,
}

struct Endian(bool);

impl Endian {
    fn u32(&self, b: &[u8], at: usize) -> Option<u32> {
        let w: [u8; 4] = b.get(at..at + 4)?.try_into().ok()?;
        Some(if self.0 {
            u32::from_le_bytes(w)
        } else {
            u32::from_be_bytes(w)
        })
    }

    fn i32(&self, b: &[u8], at: usize) -> Option<i32> {
        self.u32(b, at).map(|w| w as i32)
    }

    /// A data element's tag at `at`: (type, size, data offset, offset after the padding),
    /// in the long or the small format.
    fn tag(&self, b: &[u8], at: usize) -> Option<(u32, usize, usize, usize)> {
        let w = self.u32(b, at)?;
        if w >> 16 != 0 {
            let size = (w >> 16) as usize;
            if size > 4 {
                return None;
            }
            return Some((w & 0xffff, size, at + 4, at + 8));
        }
        let size = self.u32(b, at + 4)? as usize;
        let data = at + 8;
        Some((
            w,
            size,
            data,
            data.checked_add(size.checked_add(7)? / 8 * 8)?,
        ))
    }
}

/// Parses the bytes of a MAT v5 file (`path` names it in errors).
pub fn parse(bytes: &[u8], path: &Path, spec: &DataSpec) -> Result<IoData, LoopError> {
    let bad = |problem: String| LoopError::Data {
        path: path.to_owned(),
        problem,
    };
    if !is_mat5(bytes) {
        return Err(bad("not a MAT v5 file (no 128-byte MAT header)".into()));
    }
    let e = Endian(&bytes[126..128] == b"IM");
    let elements = elements(bytes, &e).map_err(bad)?;
    let wanted: Vec<&str> = match spec.ts {
        Some(_) => vec![spec.input.as_str(), spec.output.as_str()],
        None => vec![
            spec.time_variable(),
            spec.input.as_str(),
            spec.output.as_str(),
        ],
    };
    let mut seen: Vec<(String, u8)> = Vec::new();
    let mut found: Vec<Option<Column>> = vec![None, None, None];
    for el in &elements {
        let head = peek(el).map_err(|p| bad(format!("the variable at byte {}: {p}", el.offset)))?;
        let info = info(&head, &e).map_err(|p| {
            bad(format!(
                "the variable at byte {}: {p}: not a MAT file MATLAB wrote",
                el.offset
            ))
        })?;
        seen.push((info.name.clone(), info.class));
        let Some(slot) = wanted.iter().position(|w| *w == info.name) else {
            continue;
        };
        if found[slot].is_some() {
            return Err(bad(format!("two variables are named `{}`", info.name)));
        }
        found[slot] = Some(
            column(bytes, el, &info).map_err(|p| bad(format!("variable `{}`: {p}", info.name)))?,
        );
    }
    let names: Vec<&str> = seen.iter().map(|(n, _)| n.as_str()).collect();
    let hint = match seen.iter().find(|(_, class)| *class == 2) {
        Some((s, _)) => format!(
            "; `{s}` is a struct: MATLAB's save(FILE, '-struct', '{s}') saves its fields as variables"
        ),
        None => String::new(),
    };
    let option = ["--time-column", "--input-column", "--output-column"];
    let offset = if spec.ts.is_some() { 1 } else { 0 };
    for (i, c) in found.iter().enumerate().take(wanted.len()) {
        if c.is_none() {
            let also = if i + offset == 0 {
                ", or give the sample time of data without one with --ts"
            } else {
                ""
            };
            return Err(bad(format!(
                "no variable `{}` (the file holds {}; name the data's variables with {}{also}){hint}",
                wanted[i],
                if names.is_empty() {
                    "no variables".to_string()
                } else {
                    names.join(", ")
                },
                option[i + offset],
            )));
        }
    }
    let mut found = found.into_iter().flatten();
    let time = match spec.ts {
        Some(ts) => {
            if names.contains(&spec.time_variable()) {
                return Err(bad(format!(
                    "both a time variable `{}` and --ts were given: the sample time comes from one of \
                     them (without --ts, from the time variable)",
                    spec.time_variable()
                )));
            }
            Time::Given(ts)
        }
        None => Time::Column(found.next().expect("checked above")),
    };
    let (u, y) = (
        found.next().expect("checked above"),
        found.next().expect("checked above"),
    );
    columns::check(path, Rows::Elements, time, u, y)
}

/// The file's top-level elements after the header.
fn elements<'a>(bytes: &'a [u8], e: &Endian) -> Result<Vec<Element<'a>>, String> {
    let mut out = Vec::new();
    let mut at = HEADER;
    // An element needs its 8-byte tag; fewer bytes at the end are padding.
    while at + 8 <= bytes.len() {
        let typ = e.u32(bytes, at).expect("in bounds");
        let size = e.u32(bytes, at + 4).expect("in bounds") as usize;
        let end = (at + 8)
            .checked_add(size)
            .filter(|&end| end <= bytes.len())
            .ok_or_else(|| {
                format!(
                    "the element at byte {at} declares {size} bytes, but only {} follow: the file is cut off",
                    bytes.len() - at - 8
                )
            })?;
        if typ == MI_MATRIX || typ == MI_COMPRESSED {
            out.push(Element {
                body: &bytes[at..end],
                compressed: typ == MI_COMPRESSED,
                offset: at,
            });
        }
        // Uncompressed elements are padded to 8 bytes; compressed ones are not.
        at = if typ == MI_COMPRESSED {
            end
        } else {
            at + 8 + size.div_ceil(8) * 8
        };
    }
    Ok(out)
}

/// The first bytes of a variable's miMATRIX element (its tag included), inflated as far as
/// [`PEEK`] if it is compressed.
fn peek(el: &Element<'_>) -> Result<Vec<u8>, String> {
    if !el.compressed {
        return Ok(el.body[..el.body.len().min(PEEK)].to_vec());
    }
    let mut head = Vec::with_capacity(PEEK);
    flate2::read::ZlibDecoder::new(&el.body[8..])
        .take(PEEK as u64)
        .read_to_end(&mut head)
        .map_err(|e| format!("its compressed data do not inflate ({e})"))?;
    Ok(head)
}

/// Class, flags, dimensions and name from a variable's first bytes.
fn info(head: &[u8], e: &Endian) -> Result<Info, String> {
    let short = || "its header is cut off or malformed".to_string();
    let (typ, declared) = (
        e.u32(head, 0).ok_or_else(short)?,
        e.u32(head, 4).ok_or_else(short)?,
    );
    if typ != MI_MATRIX {
        return Err(format!("an element of type {typ}, not a matrix"));
    }
    let (ft, fsize, fdata, next) = e.tag(head, 8).ok_or_else(short)?;
    if ft != 6 || fsize != 8 {
        return Err("no array flags".into());
    }
    let flags = e.u32(head, fdata).ok_or_else(short)?;
    let (dt, dsize, ddata, next) = e.tag(head, next).ok_or_else(short)?;
    if dt != 5 || dsize % 4 != 0 || dsize < 8 {
        return Err("no dimensions".into());
    }
    let dims = (0..dsize / 4)
        .map(|i| e.i32(head, ddata + 4 * i).map(i64::from).ok_or_else(short))
        .collect::<Result<Vec<_>, _>>()?;
    let (nt, nsize, ndata, _) = e.tag(head, next).ok_or_else(short)?;
    if nt != 1 {
        return Err("no name".into());
    }
    let name = head.get(ndata..ndata + nsize).ok_or_else(short)?;
    let name = String::from_utf8_lossy(name).into_owned();
    Ok(Info {
        name,
        class: (flags & 0xff) as u8,
        complex: flags & 0x0800 != 0,
        logical: flags & 0x0200 != 0,
        dims,
        declared: u64::from(declared),
    })
}

/// The values of a wanted variable: a real double or single vector.
fn column(bytes: &[u8], el: &Element<'_>, info: &Info) -> Result<Column, String> {
    let class = class_name(info.class);
    if info.class != 6 && info.class != 7 {
        return Err(format!(
            "is {class}, not a vector of doubles or singles{}",
            if (8..=15).contains(&info.class) {
                ": integer data are counts in some unit, so convert them to the SI unit as double"
            } else {
                ""
            }
        ));
    }
    if info.complex {
        return Err(format!("is complex ({class}): the data are real"));
    }
    if info.logical {
        return Err("is logical, not numbers".into());
    }
    let shape: Vec<String> = info.dims.iter().map(i64::to_string).collect();
    let n = match info.dims.as_slice() {
        [1, n] | [n, 1] if *n >= 0 => *n as u64,
        _ => {
            return Err(format!(
                "is a {} array, not a vector (1×n or n×1)",
                shape.join("×")
            ));
        }
    };
    if n > MAX_SAMPLES as u64 {
        return Err(format!(
            "has {n} elements, more than the {MAX_SAMPLES} samples a data file may hold"
        ));
    }
    let width: u64 = if info.class == 6 { 8 } else { 4 };
    let bound = n * width + SLACK;
    if info.declared > bound {
        return Err(format!(
            "declares {} bytes for its {n} elements (at most {bound}): not a MAT file MATLAB wrote",
            info.declared
        ));
    }
    // The file's header, then the variable's uncompressed element: what matfile decodes.
    let mut buf = Vec::with_capacity(HEADER + 8 + info.declared as usize);
    buf.extend_from_slice(&bytes[..HEADER]);
    if el.compressed {
        let limit = 8 + info.declared;
        flate2::read::ZlibDecoder::new(&el.body[8..])
            .take(limit + 1)
            .read_to_end(&mut buf)
            .map_err(|e| format!("its compressed data do not inflate ({e})"))?;
        if (buf.len() - HEADER) as u64 > limit {
            return Err(format!(
                "its compressed data inflate past the {limit} bytes the variable declares: \
                 refused (a compression bomb?)"
            ));
        }
    } else {
        buf.extend_from_slice(el.body);
    }
    let decoded = matfile::MatFile::parse(buf.as_slice())
        .map_err(|err| format!("cannot be decoded ({err}): the file is damaged"))?;
    let array = decoded
        .arrays()
        .first()
        .ok_or_else(|| "cannot be decoded: the file is damaged".to_string())?;
    let (values, epsilon) = match array.data() {
        matfile::NumericData::Double { real, imag: None } => (real.clone(), f64::EPSILON),
        matfile::NumericData::Single { real, imag: None } => (
            real.iter().map(|&x| f64::from(x)).collect(),
            f64::from(f32::EPSILON),
        ),
        _ => return Err("cannot be decoded as a real vector: the file is damaged".into()),
    };
    if values.len() as u64 != n {
        return Err(format!(
            "holds {} values for its {n} elements: the file is damaged",
            values.len()
        ));
    }
    Ok(Column {
        name: info.name.clone(),
        values,
        epsilon,
    })
}
