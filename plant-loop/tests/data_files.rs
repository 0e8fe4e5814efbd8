//! The identification data `pgnn train --data` reads is a file from someone else
//! (docs/hostile_input.md): a FIFO is refused without blocking, a file past
//! `io_csv::MAX_DATA_FILE_BYTES` before it is read, and bytes are parsed as the file is.

use std::path::Path;
use std::time::{Duration, Instant};

use pgnn_plant_loop::io_csv::{self, MAX_DATA_FILE_BYTES};

#[test]
fn a_fifo_or_a_huge_data_file_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("data.csv");
    untrusted_input::craft::fifo(&fifo);
    let started = Instant::now();
    let err = io_csv::read(&fifo).unwrap_err().to_string();
    assert!(err.contains("is a FIFO, not a regular file"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(5), "no blocking");

    let huge = dir.path().join("huge.csv");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(MAX_DATA_FILE_BYTES + 1)
        .unwrap();
    let err = io_csv::read(&huge).unwrap_err().to_string();
    assert!(
        err.ends_with(&format!(
            "the file holds {} bytes or more, more than the 1 GiB a data file may hold",
            MAX_DATA_FILE_BYTES + 1
        )),
        "{err}"
    );
}

#[test]
fn parsed_bytes_give_the_data_the_file_gives() {
    let rows: String = (0..12)
        .map(|k| {
            format!(
                "{},{},{}\n",
                k as f64 * 1e-3,
                2.0 * k as f64,
                -(k as f64) * 1e-3
            )
        })
        .collect();
    let text = format!("time,u,y\n{rows}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d.csv");
    std::fs::write(&path, &text).unwrap();
    let read = io_csv::read(&path).unwrap();
    let parsed = io_csv::parse(text.as_bytes(), Path::new("d.csv")).unwrap();
    assert_eq!(
        (read.ts, &read.u, &read.y),
        (parsed.ts, &parsed.u, &parsed.y)
    );
    assert_eq!(parsed.ts, 1e-3);
    assert_eq!(parsed.u[11], 22.0);
    let err = io_csv::parse(b"time,u\n0,1\n", Path::new("d.csv")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "d.csv: no column `y` (the columns are time, u; name the data's columns with --output-column)"
    );
}
