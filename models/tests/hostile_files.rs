//! Model files from others (docs/hostile_input.md): the controller FMU reads the file its `model_file`
//! names, so a FIFO, a device, a huge file or a file whose sizes overflow must be refused
//! with the reason, without blocking or allocating; and a model that would not load is
//! never written.

use std::path::Path;
use std::time::{Duration, Instant};

use pgnn_models::{
    FeedforwardModel, LearnedModel, MAX_MODEL_FILE_BYTES, ModelFileError, RegularizationRecord,
    TrainingRecord,
};
use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::params::TS;

fn pgnn1(hidden: usize) -> FeedforwardModel {
    let layout = Kind::Pgnn1.layout(hidden);
    let network = Network {
        kind: Kind::Pgnn1,
        activation: Activation::Tanh,
        hidden,
        input_norm: MinMax {
            min: vec![-1.0; layout.inputs],
            max: vec![1.0; layout.inputs],
        },
        output_norm: MinMax {
            min: vec![-100.0],
            max: vec![100.0],
        },
        ts: TS,
        params: vec![0.1; layout.len()],
    };
    let record = TrainingRecord {
        data_hash: "00".into(),
        seed: 1,
        restarts: 1,
        restart: 0,
        epochs: 3,
        termination: "max epochs".into(),
        train_mse: 1.0,
        validation_mse: 1.5,
        test_mse: 2.0,
        guard_passed: true,
        ..TrainingRecord::set_by_hand()
    };
    FeedforwardModel::learned(LearnedModel::new(network, record))
}

fn read_err(path: &Path) -> String {
    FeedforwardModel::read(path).unwrap_err().to_string()
}

#[test]
fn a_sound_learned_model_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.json");
    let m = pgnn1(2);
    m.write(&p).unwrap();
    assert_eq!(FeedforwardModel::read(&p).unwrap(), m);
}

#[test]
fn the_regularization_record_is_optional_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.json");
    let plain = pgnn1(2);
    // A plain model's file has no field for it (older files are byte for byte the same).
    assert!(!plain.to_json().contains("regularization"));
    for record in [
        RegularizationRecord::Physics {
            lambda: 1.2e-3,
            l_curve: true,
        },
        RegularizationRecord::Orthogonal { beta: 0.5 },
    ] {
        let FeedforwardModel::Pgnn1(mut learned) = plain.clone() else {
            unreachable!()
        };
        learned.training.regularization = Some(record);
        let m = FeedforwardModel::Pgnn1(learned);
        m.write(&p).unwrap();
        assert_eq!(FeedforwardModel::read(&p).unwrap(), m);
        // Removing the field gives the plain model's file, which loads as plain.
        let text = std::fs::read_to_string(&p).unwrap();
        let start = text
            .find(",\n    \"regularization\"")
            .expect("the field is written");
        let end = start + text[start..].find('}').unwrap() + 1;
        let stripped = format!("{}{}", &text[..start], &text[end..]);
        assert_eq!(stripped, plain.to_json());
    }
    // An unknown method or field is refused with the reason.
    let text = plain.to_json().replacen(
        "\"guard_passed\": true",
        "\"guard_passed\": true, \"regularization\": {\"method\": \"ridge\", \"lambda\": 1}",
        1,
    );
    std::fs::write(&p, text).unwrap();
    let e = read_err(&p);
    assert!(e.contains("malformed") && e.contains("ridge"), "{e}");
}

#[test]
fn fifos_devices_and_huge_files_are_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.json");
    untrusted_input::craft::fifo(&fifo);
    let start = Instant::now();
    let err = read_err(&fifo);
    assert!(err.contains("is a FIFO, not a regular file"), "{err}");
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "blocked on the FIFO"
    );
    let err = read_err(Path::new("/dev/zero"));
    assert!(
        err.contains("/dev/zero is a device, not a regular file"),
        "{err}"
    );
    // A sparse file past the cap: refused by its size, nothing read.
    let huge = dir.path().join("huge.json");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(4 << 30)
        .unwrap();
    let start = Instant::now();
    let err = read_err(&huge);
    assert!(
        err.contains("holds 4294967296 bytes") && err.contains("limit of 16 MiB"),
        "{err}"
    );
    assert!(start.elapsed() < Duration::from_secs(1));
    assert_eq!(MAX_MODEL_FILE_BYTES, 16 << 20);
    assert!(matches!(
        FeedforwardModel::read(&huge),
        Err(ModelFileError::Read { .. })
    ));
}

#[test]
fn a_hidden_size_whose_parameter_count_wraps_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("wrap.json");
    // 10 * 2^63 + 1 wraps to 1 in release builds: one parameter would pass.
    let text = pgnn1(2).to_json();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["network"]["hidden"] = serde_json::json!(1u64 << 63);
    v["network"]["params"] = serde_json::json!([0.5]);
    std::fs::write(&p, v.to_string()).unwrap();
    let err = read_err(&p);
    assert!(
        err.contains(
            "9223372036854775808 hidden neurons, more than the 4096 a model file may have"
        ),
        "{err}"
    );
    v["network"]["hidden"] = serde_json::json!(3);
    std::fs::write(&p, v.to_string()).unwrap();
    let err = read_err(&p);
    assert!(
        err.contains("pgnn1 network with 3 hidden neurons needs 31 parameters, got 1"),
        "{err}"
    );
}

#[test]
fn a_model_with_non_finite_losses_is_not_written() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nan.json");
    let FeedforwardModel::Pgnn1(mut m) = pgnn1(2) else {
        unreachable!()
    };
    m.training.test_mse = f64::NAN;
    let err = FeedforwardModel::Pgnn1(m).write(&p).unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidData);
    assert_eq!(
        err.to_string(),
        "training.test_mse is not a finite number: the model file would not load"
    );
    assert!(!p.exists());
}
