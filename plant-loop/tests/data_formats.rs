//! Every bad data file is refused with a message that names the file, the column or
//! variable and the first bad row or element (docs/hostile_input.md). The MAT v5 files are
//! written here byte by byte (the format's tags), so that cases no MATLAB would write (a
//! lying size, a compression bomb) can be made too; tests/test_data_files.py writes them
//! with scipy and h5py.

use std::io::Write;
use std::path::Path;

use pgnn_plant_loop::data::{DataSpec, parse_identification_data, read_identification_data};

fn spec() -> DataSpec {
    DataSpec::default()
}

fn err(bytes: &[u8], name: &str, spec: &DataSpec) -> String {
    let e = parse_identification_data(bytes, Path::new(name), spec).unwrap_err();
    e.to_string()
}

fn csv(n: usize) -> String {
    let mut s = String::from("time,u,y\n");
    for k in 0..n {
        s += &format!("{},{},{}\n", k as f64 * 1e-4, k as f64, k as f64 * 1e-6);
    }
    s
}

/// [`csv`] of 20 samples with row `row` (as a spreadsheet counts, the header row 1) replaced.
fn edit(row: usize, line: &str) -> String {
    let mut lines: Vec<String> = csv(20).lines().map(str::to_owned).collect();
    lines[row - 1] = line.to_owned();
    lines.join("\n") + "\n"
}

#[test]
fn bad_csv_files_name_the_column_and_the_row() {
    let cases: Vec<(String, &str)> = vec![
        (String::new(), "d.csv: the file is empty"),
        (
            csv(20).replace("time,u,y", "t,u,y"),
            "no column `time` (the columns are t, u, y; name the data's columns with --time-column, or give the sample time of data without one with --ts)",
        ),
        (
            edit(7, "0.0005,,0"),
            "column `u`, row 7: is empty; gaps and NaN rows are not filled or dropped",
        ),
        (
            edit(7, "0.0005,NaN,0"),
            "column `u`, row 7: `NaN` is not a finite number",
        ),
        (
            edit(7, "0.0005,inf,0"),
            "column `u`, row 7: `inf` is not a finite number",
        ),
        (
            edit(7, "0.0005,5 N,0"),
            "column `u`, row 7: `5 N` is not a number",
        ),
        (edit(7, "0.0005,5"), "found record with 2 fields"),
        (
            edit(7, "0.0005,5,50"),
            "column `y`, row 7: 50 is beyond ±10 m; positions are read in metres",
        ),
        (
            edit(7, "0.0005,5e7,0"),
            "column `u`, row 7: 5e7 is beyond ±1e6 N; forces are read in newtons",
        ),
        (
            edit(7, "0.00051,5,0"),
            "the time column is not uniformly sampled: row 7 steps 0.00011 s after row 6, but row 3 steps 0.0001 s after row 2",
        ),
        (
            csv(20).replace("time,u,y", "time,u,u"),
            "two columns are named `u`",
        ),
        (csv(5), "only 5 samples"),
    ];
    for (text, expected) in &cases {
        let e = err(text.as_bytes(), "d.csv", &spec());
        assert!(
            e.starts_with("d.csv: ") && e.contains(expected),
            "{expected}\n{e}"
        );
    }
    let with_ts = DataSpec {
        ts: Some(1e-4),
        ..spec()
    };
    let e = err(csv(20).as_bytes(), "d.csv", &with_ts);
    assert!(
        e.contains("both a time column `time` and --ts were given"),
        "{e}"
    );
}

#[test]
fn a_csv_without_a_time_column_takes_the_sample_time_given() {
    let text: String = std::iter::once("F,x\n".to_string())
        .chain((0..20).map(|k| format!("{k},{}\n", k as f64 * 1e-6)))
        .collect();
    let spec = DataSpec {
        input: "F".into(),
        output: "x".into(),
        ts: Some(1.25e-4),
        ..spec()
    };
    let data = parse_identification_data(text.as_bytes(), Path::new("d.csv"), &spec).unwrap();
    assert_eq!(data.ts, 1.25e-4);
    assert_eq!(data.u[19], 19.0);
}

/// A MAT v5 element: tag and data padded to 8 bytes.
fn element(typ: u32, data: &[u8]) -> Vec<u8> {
    let mut e = typ.to_le_bytes().to_vec();
    e.extend((data.len() as u32).to_le_bytes());
    e.extend(data);
    e.resize(e.len().div_ceil(8) * 8, 0);
    e
}

/// A MAT v5 matrix variable: class (6 double, 7 single, 12 int32, ...), flags, dimensions,
/// name and the values stored as `data_type` (9 double, 7 single, 5 int32).
fn matrix(
    name: &str,
    class: u32,
    flags: u32,
    dims: &[i32],
    data_type: u32,
    values: &[u8],
) -> Vec<u8> {
    let mut body = element(
        6,
        &[(class | flags << 8).to_le_bytes(), 0u32.to_le_bytes()].concat(),
    );
    body.extend(element(
        5,
        &dims
            .iter()
            .flat_map(|d| d.to_le_bytes())
            .collect::<Vec<_>>(),
    ));
    body.extend(element(1, name.as_bytes()));
    body.extend(element(data_type, values));
    element(14, &body)
}

fn doubles(v: impl IntoIterator<Item = f64>) -> Vec<u8> {
    v.into_iter().flat_map(f64::to_le_bytes).collect()
}

fn compressed(el: &[u8]) -> Vec<u8> {
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(el).unwrap();
    let z = z.finish().unwrap();
    let mut e = 15u32.to_le_bytes().to_vec();
    e.extend((z.len() as u32).to_le_bytes());
    e.extend(z);
    e
}

fn mat(variables: &[Vec<u8>]) -> Vec<u8> {
    let mut h = b"MATLAB 5.0 MAT-file, written by a test".to_vec();
    h.resize(116, b' ');
    h.extend([0; 8]);
    h.extend([0x00, 0x01, b'I', b'M']);
    for v in variables {
        h.extend(v);
    }
    h
}

const N: usize = 20;

fn good(name: &str, f: impl Fn(usize) -> f64) -> Vec<u8> {
    matrix(name, 6, 0, &[N as i32, 1], 9, &doubles((0..N).map(f)))
}

fn t() -> Vec<u8> {
    good("t", |k| k as f64 * 1e-4)
}
fn u() -> Vec<u8> {
    good("u", |k| k as f64)
}
fn y() -> Vec<u8> {
    good("y", |k| k as f64 * 1e-6)
}

#[test]
fn a_mat_file_written_by_hand_is_read_compressed_or_not() {
    let plain = mat(&[t(), u(), y()]);
    let data = parse_identification_data(&plain, Path::new("d.mat"), &spec()).unwrap();
    assert_eq!((data.ts, data.u[3], data.y[19]), (1e-4, 3.0, 19.0 * 1e-6));
    let packed = mat(&[compressed(&t()), compressed(&u()), compressed(&y())]);
    let again = parse_identification_data(&packed, Path::new("d.mat"), &spec()).unwrap();
    assert_eq!(data, again);
}

#[test]
fn bad_mat_files_name_the_variable_and_the_element() {
    let int32: Vec<u8> = (0..N as i32).flat_map(i32::to_le_bytes).collect();
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (
            mat(&[]),
            "d.mat: no variable `t` (the file holds no variables; name the data's variables with --time-column, or give the sample time of data without one with --ts)",
        ),
        (
            mat(&[t(), u()]),
            "no variable `y` (the file holds t, u; name the data's variables with --output-column)",
        ),
        (
            mat(&[t(), u(), matrix("y", 12, 0, &[N as i32, 1], 5, &int32)]),
            "variable `y`: is int32, not a vector of doubles or singles: integer data are counts",
        ),
        (
            mat(&[
                t(),
                u(),
                matrix(
                    "y",
                    6,
                    0x08,
                    &[N as i32, 1],
                    9,
                    &doubles((0..N).map(|_| 0.0)),
                ),
            ]),
            "variable `y`: is complex (double)",
        ),
        (
            mat(&[t(), u(), matrix("y", 2, 0, &[1, 1], 9, &[])]),
            "variable `y`: is a struct",
        ),
        (
            mat(&[t(), u(), matrix("y", 5, 0, &[N as i32, 1], 9, &[])]),
            "variable `y`: is sparse",
        ),
        (
            mat(&[
                t(),
                u(),
                matrix("y", 6, 0, &[2, 10], 9, &doubles((0..N).map(|_| 0.0))),
            ]),
            "variable `y`: is a 2×10 array, not a vector (1×n or n×1)",
        ),
        (
            mat(&[
                t(),
                u(),
                matrix("y", 6, 0, &[1, 19], 9, &doubles((0..19).map(|_| 0.0))),
            ]),
            "the variables differ in length: `t` 20, `u` 20, `y` 19",
        ),
        (
            mat(&[t(), good("u", |k| if k == 4 { f64::NAN } else { 0.0 }), y()]),
            "variable `u`, element 5: NaN is not a finite number; gaps and NaN rows are not filled or dropped, so cut the record where it is whole (elements counted from 1, as MATLAB indexes)",
        ),
        (
            mat(&[t(), u(), good("y", |k| k as f64 * 5.0)]),
            "variable `y`, element 4: 15 is beyond ±10 m",
        ),
        (
            mat(&[
                good(
                    "t",
                    |k| if k < 9 { k as f64 } else { k as f64 + 1.0 } * 1e-4,
                ),
                u(),
                y(),
            ]),
            "the time column is not uniformly sampled: element 10 steps 0.0002 s after element 9, but element 2 steps 0.0001 s after element 1",
        ),
        (
            mat(&[t(), u(), y()])[..400].to_vec(),
            "the element at byte 352 declares 216 bytes, but only 40 follow: the file is cut off",
        ),
        (b"MATLAB 5.0".to_vec(), "not a MAT file this reader knows"),
    ];
    for (bytes, expected) in &cases {
        let e = err(bytes, "d.mat", &spec());
        assert!(
            e.starts_with("d.mat: ") && e.contains(expected),
            "{expected}\n{e}"
        );
    }
    let e = err(
        &mat(&[t(), u(), y()]),
        "d.mat",
        &DataSpec {
            ts: Some(1e-4),
            ..spec()
        },
    );
    assert!(
        e.contains("both a time variable `t` and --ts were given"),
        "{e}"
    );
}

#[test]
fn a_compressed_variable_inflates_only_to_the_size_its_elements_need() {
    // A variable that declares 20 doubles but inflates to 64 MiB of zeros after them.
    let mut bomb = u();
    bomb.extend(vec![0u8; 64 << 20]);
    let file = mat(&[t(), compressed(&bomb), y()]);
    assert!(file.len() < 1 << 20, "{} bytes", file.len());
    let e = err(&file, "d.mat", &spec());
    assert!(
        e.contains("variable `u`: its compressed data inflate past the 224 bytes the variable declares: refused (a compression bomb?)"),
        "{e}"
    );
    // One that declares more bytes than its elements need.
    let mut liar = u();
    liar[4..8].copy_from_slice(&(1u32 << 30).to_le_bytes());
    let e = err(&mat(&[t(), compressed(&liar), y()]), "d.mat", &spec());
    assert!(
        e.contains("variable `u`: declares 1073741824 bytes for its 20 elements"),
        "{e}"
    );
    // Variables not asked for are never inflated in full.
    let other = compressed(
        &[
            matrix("big", 6, 0, &[1, 1], 9, &doubles([0.0])),
            vec![0; 64 << 20],
        ]
        .concat(),
    );
    let data =
        parse_identification_data(&mat(&[other, t(), u(), y()]), Path::new("d.mat"), &spec());
    assert!(data.is_ok(), "{data:?}");
}

#[test]
fn files_are_read_by_their_bytes_and_a_mat_name_asks_for_a_mat_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("data.csv");
    std::fs::write(&path, mat(&[t(), u(), y()])).unwrap();
    assert_eq!(read_identification_data(&path, &spec()).unwrap().ts, 1e-4);
    let path = dir.path().join("data.mat");
    std::fs::write(&path, csv(20)).unwrap();
    let e = read_identification_data(&path, &spec())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("data.mat: not a MAT file this reader knows"),
        "{e}"
    );
    let path = dir.path().join("empty.csv");
    std::fs::write(&path, "").unwrap();
    let e = read_identification_data(&path, &spec())
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with("empty.csv: the file is empty: a header row naming the columns is expected"),
        "{e}"
    );
}
