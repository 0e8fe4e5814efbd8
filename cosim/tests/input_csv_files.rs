//! The input CSV of `pgnn simulate --input` is a file from someone else (docs/hostile_input.md): a FIFO
//! is refused without blocking, a file past the text-size limit before it is read, and a
//! sound one still reads.

use std::time::{Duration, Instant};

use pgnn_cosim::input::InputTable;
use pgnn_cosim::{Causality, ValueType, VariableInfo};

/// The default `--max-text-size` (64 MiB).
fn default_cap() -> u64 {
    untrusted_input::Limits::default().max_text_size
}

fn vars() -> Vec<VariableInfo> {
    vec![VariableInfo::new("u", 0, ValueType::Real, Causality::Input)]
}

#[test]
fn a_fifo_or_a_huge_input_csv_is_refused_and_a_sound_one_reads() {
    let dir = tempfile::tempdir().unwrap();
    let sound = dir.path().join("in.csv");
    std::fs::write(&sound, "time,u\n0,1\n1,3\n").unwrap();
    let table = InputTable::read(&sound, &vars(), default_cap()).unwrap();
    assert_eq!(table.names().collect::<Vec<_>>(), ["u"]);

    let fifo = dir.path().join("fifo.csv");
    untrusted_input::craft::fifo(&fifo);
    let started = Instant::now();
    let err = InputTable::read(&fifo, &vars(), default_cap())
        .unwrap_err()
        .to_string();
    assert!(err.contains("is a FIFO, not a regular file"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(5), "no blocking");

    // A sparse file of 65 MiB: refused by its size, not read.
    let huge = dir.path().join("huge.csv");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    let err = InputTable::read(&huge, &vars(), default_cap())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("past the max-text-size limit of 64 MiB"),
        "{err}"
    );
}

#[test]
fn the_input_csv_is_read_within_the_runs_text_size_limit() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("in.csv");
    let mut text = String::from("time,u\n");
    for i in 0..400 {
        text.push_str(&format!("{i},{}\n", i % 7));
    }
    std::fs::write(&csv, &text).unwrap();
    assert!(text.len() > 2048, "{}", text.len());
    let err = InputTable::read(&csv, &vars(), 1 << 10)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("past the max-text-size limit of 1 KiB"),
        "{err}"
    );
    let table = InputTable::read(&csv, &vars(), text.len() as u64).unwrap();
    assert_eq!(table.value(0, 8.0), pgnn_cosim::Value::Real(1.0));
}
