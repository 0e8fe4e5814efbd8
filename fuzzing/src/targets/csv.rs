//! The CSV readers: the fmpy-style input CSV of `pgnn simulate --input`
//! (`pgnn_cosim::input::InputTable`, against the controller's inputs), the
//! identification data of `pgnn train --data` (`pgnn_plant_loop::io_csv`) and the parameter
//! sets of `pgnn batch --sets` (`pgnn_cosim::sets`); and the data files of
//! `pgnn train --data` in every format (`pgnn_plant_loop::data`).

use std::path::Path;

use pgnn_cosim::input::InputTable;
use pgnn_cosim::{Causality, ValueType, VariableInfo};

/// Inputs of every type the table handles, and an output it must refuse.
pub fn variables() -> Vec<VariableInfo> {
    vec![
        VariableInfo::new("y", 0, ValueType::Real, Causality::Input),
        VariableInfo::new("r_next", 1, ValueType::Real, Causality::Input),
        VariableInfo::new("cycles", 2, ValueType::Integer, Causality::Input),
        VariableInfo::new("enabled", 3, ValueType::Boolean, Causality::Input),
        VariableInfo::new("u", 4, ValueType::Real, Causality::Output),
    ]
}

/// Parses an input table; a table that parses is sampled before, between and after its
/// rows.
pub fn input_csv(data: &[u8]) {
    let Some(text) = super::text(data) else {
        return;
    };
    let Ok(table) = InputTable::parse(text, Path::new("input.csv"), &variables()) else {
        return;
    };
    let columns = table.names().count();
    for t in [-1.0, 0.0, 0.5, 1.0, 1e300] {
        for j in 0..columns {
            let _ = table.value(j, t);
        }
    }
}

/// Parses identification data (`time,u,y`).
pub fn training_csv(data: &[u8]) {
    let _ = pgnn_plant_loop::io_csv::parse(data, Path::new("identification.csv"));
}

/// Parses a data file of any format (`pgnn train --data`: CSV, MAT v5/v7, MAT v7.3), as a
/// `.mat` file with the default names and as a CSV or MAT file without a time column; data
/// that parse are finite, of one length and uniformly sampled.
pub fn data_file(data: &[u8]) {
    use pgnn_plant_loop::data::{DataSpec, parse_identification_data};
    let without_time = DataSpec {
        ts: Some(1.25e-4),
        ..DataSpec::default()
    };
    for (name, spec) in [("data.mat", DataSpec::default()), ("data", without_time)] {
        if let Ok(d) = parse_identification_data(data, Path::new(name), &spec) {
            assert!(d.ts > 0.0 && d.ts.is_finite());
            assert_eq!(d.u.len(), d.y.len());
            assert!(d.u.iter().chain(&d.y).all(|x| x.is_finite()));
        }
    }
}

/// Parses a sets file; the sets that parse must keep the promises the batch relies on:
/// numbered rows in order, names that are one plain file name each, and unique.
pub fn batch_sets(data: &[u8]) {
    let Some(text) = super::text(data) else {
        return;
    };
    let Ok(sets) = pgnn_cosim::sets::parse_sets(text, Path::new("sets.csv")) else {
        return;
    };
    assert!(!sets.is_empty() && sets.len() <= pgnn_cosim::sets::MAX_SETS);
    let mut names = std::collections::HashSet::new();
    for (i, set) in sets.iter().enumerate() {
        assert_eq!(set.row, i + 1);
        assert!(
            !set.name.is_empty()
                && !set.name.starts_with('.')
                && !set.name.contains(['/', '\\', '\0']),
            "unusable name {:?} accepted",
            set.name
        );
        assert!(names.insert(set.name.as_str()), "duplicate {:?}", set.name);
    }
}
