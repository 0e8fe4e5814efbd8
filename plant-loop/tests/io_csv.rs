//! The identification CSV: written and read back bit for bit, bad files refused by row.

use pgnn_physics::identification::IoData;
use pgnn_plant_loop::LoopError;
use pgnn_plant_loop::io_csv::{read, write, write_with_reference};

#[test]
fn data_read_back_is_the_same_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ident.csv");
    let data = IoData {
        ts: 1e-4,
        u: (0..50)
            .map(|k| (f64::from(k) * 0.37).sin() * 80.0 + 1e-17)
            .collect(),
        y: (0..50)
            .map(|k| f64::from(k).sqrt() * 1.234_567_890_123e-3)
            .collect(),
    };
    write(&path, &data).unwrap();
    assert_eq!(read(&path).unwrap(), data);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("time,u,y\n0,"), "{text}");
}

#[test]
fn bad_files_are_refused_with_the_row_or_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    let rows = |n: usize| -> String {
        (0..n)
            .map(|k| format!("{},{},{}\n", k as f64 * 1e-3, k, k))
            .collect()
    };
    let cases = [
        (format!("time,u\n{}", rows(20)), "no column `y`"),
        (
            format!("time,u,y\n{}0.02,nan,1\n", rows(20)),
            "column `u`, row 22: `nan` is not a finite number",
        ),
        (format!("time,u,y\n{}", rows(5)), "only 5 samples"),
    ];
    for (text, expected) in &cases {
        std::fs::write(&path, text).unwrap();
        let err = read(&path).unwrap_err();
        assert!(matches!(err, LoopError::Data { .. }), "{err}");
        assert!(err.to_string().contains(expected), "{expected}: {err}");
        assert!(err.to_string().contains("bad.csv"), "{err}");
    }
    std::fs::write(
        &path,
        "time,u,y\n1,0,0\n".to_string() + &"0,0,0\n".repeat(12),
    )
    .unwrap();
    assert!(
        read(&path)
            .unwrap_err()
            .to_string()
            .contains("time does not increase")
    );
}

#[test]
fn the_reference_column_is_written_and_ignored_on_reading() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ident.csv");
    let data = IoData {
        ts: 2e-4,
        u: (0..20).map(f64::from).collect(),
        y: (0..20).map(|k| f64::from(k) * 1e-6).collect(),
    };
    let r: Vec<f64> = (0..20).map(|k| f64::from(k) * 2e-6).collect();
    write_with_reference(&path, &data, &r).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.starts_with("time,u,y,r\n0,0,0,0\n0.0002,1,0.000001,0.000002\n"),
        "{text}"
    );
    // The sample time comes from the time column.
    assert_eq!(read(&path).unwrap(), data);
    assert!(write_with_reference(&path, &data, &r[1..]).is_err());
}

#[test]
fn a_time_column_that_is_not_uniform_is_refused_naming_the_row() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("gap.csv");
    let mut text = String::from("time,u,y\n");
    for k in 0..30 {
        // One sample missing after row 11 (time 0.0009 s).
        let k = if k >= 10 { k + 1 } else { k };
        text += &format!("{},0,0\n", k as f64 * 1e-4);
    }
    std::fs::write(&path, text).unwrap();
    let err = read(&path).unwrap_err().to_string();
    assert!(
        err.contains("the time column is not uniformly sampled: row 12 steps 0.0002")
            && err.contains("after row 11"),
        "{err}"
    );
}
