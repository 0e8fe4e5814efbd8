//! The identification CSV: written and read back bit for bit, bad files refused by row.

use pgnn_physics::identification::IoData;
use pgnn_study::StudyError;
use pgnn_study::io_csv::{read, write};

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
            "row 22: not a finite number in column 2",
        ),
        (format!("time,u,y\n{}", rows(5)), "only 5 samples"),
    ];
    for (text, expected) in &cases {
        std::fs::write(&path, text).unwrap();
        let err = read(&path).unwrap_err();
        assert!(matches!(err, StudyError::Data { .. }), "{err}");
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
