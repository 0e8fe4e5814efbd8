//! The sets file of `pgnn batch`: one parameter set per row, named by its `name` column
//! (or `set-<row>`); each name is a result file, so names must be usable and unique.
//!
//! The file comes from someone else (docs/hostile_input.md): [`read_sets`] reads it only if it is a
//! regular file within the text-size limit (a FIFO would block, a device or a huge file
//! would exhaust the memory), and [`parse_sets`] (the fuzz target's entry) bounds the
//! number of sets, columns and values ([`MAX_SETS`], [`MAX_COLUMNS`], [`MAX_VALUES`]):
//! each value costs about 80 bytes held against 1 byte of the file (a comma), so a 64 MiB
//! file of empty fields would otherwise take some 5 GB.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The most sets one file may hold: far above any sweep one machine or Slurm array runs
/// (each set is a child process), far below what would exhaust the memory.
pub const MAX_SETS: usize = 1_000_000;

/// The most columns (parameters and `name`) a sets file may have.
pub const MAX_COLUMNS: usize = 10_000;

/// The most parameter values (sets times parameter columns) one file may hold: a million
/// sets of ten parameters, about 0.8 GB held.
pub const MAX_VALUES: usize = 10_000_000;

/// One row of the sets file.
#[derive(Debug, Clone, PartialEq)]
pub struct Set {
    /// Its row in the file (1 = the first after the header): the order of `summary.csv`.
    pub row: usize,
    pub name: String,
    /// `component.variable` (or, for a single FMU, `variable`) and its value as text.
    pub values: Vec<(String, String)>,
}

/// Reads the sets file `path`: a regular file of at most `max_text_size` bytes (the
/// batch's `--max-text-size`), then [`parse_sets`].
pub fn read_sets(path: &Path, max_text_size: u64) -> Result<Vec<Set>> {
    let text = untrusted_input::read_text(path, max_text_size)?;
    parse_sets(&text, path)
}

/// Parses the text of a sets file (`path` only names it in errors): a header, at least
/// one and at most [`MAX_SETS`] rows, at most [`MAX_COLUMNS`] columns and [`MAX_VALUES`]
/// values, names usable as file names and unique.
pub fn parse_sets(text: &str, path: &Path) -> Result<Vec<Set>> {
    parse_within(text, path, &BOUNDS)
}

/// The bounds of [`parse_sets`], apart so the tests can check them small.
struct Bounds {
    sets: usize,
    columns: usize,
    values: usize,
}

const BOUNDS: Bounds = Bounds {
    sets: MAX_SETS,
    columns: MAX_COLUMNS,
    values: MAX_VALUES,
};

fn parse_within(text: &str, path: &Path, bounds: &Bounds) -> Result<Vec<Set>> {
    let Bounds {
        sets: max_sets,
        columns: max_columns,
        values: max_values,
    } = *bounds;
    let bad = |problem: String| Error::Sets {
        path: PathBuf::from(path),
        problem,
    };
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| bad(e.to_string()))?;
    if header.len() > max_columns {
        return Err(bad(format!(
            "{} columns, more than the {max_columns} a sets file may have",
            header.len()
        )));
    }
    let header: Vec<String> = header.iter().map(|h| h.trim().to_owned()).collect();
    // Every row has as many fields as the header (the reader refuses others).
    let per_row = header.iter().filter(|c| *c != "name").count();
    let mut sets = Vec::new();
    for (index, record) in reader.records().enumerate() {
        let row = index + 1;
        if row > max_sets {
            return Err(bad(format!(
                "more than {max_sets} parameter sets (the most one batch runs)"
            )));
        }
        if row.saturating_mul(per_row) > max_values {
            return Err(bad(format!(
                "more than {max_values} parameter values ({row} sets of {per_row} parameters; the most one batch holds)"
            )));
        }
        let record = record.map_err(|e| bad(e.to_string()))?;
        let mut set = Set {
            row,
            name: format!("set-{row:04}"),
            values: Vec::new(),
        };
        for (column, field) in header.iter().zip(record.iter()) {
            if column == "name" {
                set.name = field.trim().to_owned();
            } else {
                set.values.push((column.clone(), field.to_owned()));
            }
        }
        if !usable_name(&set.name) {
            return Err(bad(format!("row {row}: unusable name \"{}\"", set.name)));
        }
        sets.push(set);
    }
    if sets.is_empty() {
        return Err(bad("no parameter sets".into()));
    }
    // Each name is a result file: two sets of one name would write one CSV at once.
    let mut rows: HashMap<&str, usize> = HashMap::new();
    for set in &sets {
        if let Some(first) = rows.insert(&set.name, set.row) {
            return Err(bad(format!(
                "rows {first} and {} are both named \"{}\"; set names must be unique (each names a result file)",
                set.row, set.name
            )));
        }
    }
    Ok(sets)
}

/// A name that is one file name in the output folder, not hidden (the batch's own
/// temporary files start with a dot) and not a path.
fn usable_name(name: &str) -> bool {
    !name.is_empty() && !name.contains(['/', '\\', '\0']) && !name.starts_with('.')
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sets_of(text: &str) -> std::result::Result<Vec<Set>, String> {
        parse_sets(text, Path::new("sets.csv")).map_err(|e| e.to_string())
    }

    #[test]
    fn rows_are_named_and_numbered() {
        let sets = sets_of("name,a.k,a.T\nlow,1,0.1\n,2,0.2\n").unwrap_err();
        assert!(sets.contains("sets.csv: row 2: unusable name"), "{sets}");
        let sets = sets_of("a.k,a.T\n1,0.1\n2,0.2\n").unwrap();
        assert_eq!(sets[1].name, "set-0002");
        assert_eq!(sets[1].row, 2);
        assert_eq!(
            sets[1].values,
            vec![("a.k".into(), "2".into()), ("a.T".into(), "0.2".into())]
        );
    }

    #[test]
    fn names_must_be_unique_and_plain() {
        let e = sets_of("name,a.k\nx,1\ny,2\nx,3\n").unwrap_err();
        assert!(e.contains("rows 1 and 3 are both named \"x\""), "{e}");
        for bad in ["../x", ".hidden", "a/b"] {
            let e = sets_of(&format!("name,a.k\n{bad},1\n")).unwrap_err();
            assert!(e.contains("unusable name"), "{e}");
        }
        let e = sets_of("name,a.k\n").unwrap_err();
        assert_eq!(e, "sets.csv: no parameter sets");
        let e = sets_of("name,a.k\nx,1\ny,2,3\n").unwrap_err();
        assert!(e.starts_with("sets.csv: "), "{e}");
    }

    #[test]
    fn the_sets_columns_and_values_are_bounded() {
        let small = Bounds {
            sets: 3,
            columns: 4,
            values: 6,
        };
        let within = |text: &str| parse_within(text, Path::new("sets.csv"), &small);
        assert_eq!(within("a.k\n1\n2\n3\n").unwrap().len(), 3);
        let e = within("a.k\n1\n2\n3\n4\n").unwrap_err().to_string();
        assert!(
            e.ends_with("more than 3 parameter sets (the most one batch runs)"),
            "{e}"
        );
        // The name column counts as a column, not as a value.
        let sets = within("name,a,b,c\nx,1,2,3\ny,4,5,6\n").unwrap();
        assert_eq!(sets[1].values.len(), 3);
        let e = within("name,a,b,c\nx,1,2,3\ny,4,5,6\nz,7,8,9\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("more than 6 parameter values (3 sets of 3 parameters"),
            "{e}"
        );
        let e = within("a,b,c,d,e\n1,2,3,4,5\n").unwrap_err().to_string();
        assert!(e.contains("5 columns, more than the 4"), "{e}");
        // The production column bound, checked on the header alone.
        let header: Vec<String> = (0..=MAX_COLUMNS).map(|i| format!("c{i}")).collect();
        let e = sets_of(&format!("{}\n", header.join(","))).unwrap_err();
        assert!(
            e.contains("10001 columns, more than the 10000 a sets file may have"),
            "{e}"
        );
    }
}
