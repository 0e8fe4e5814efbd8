//! The sets file of `pgnn batch`: one parameter set per row, named by its `name` column
//! (or `set-<row>`); each name is a result file, so names must be usable and unique.
//!
//! The file comes from someone else (issue 12): [`read_sets`] reads it only if it is a
//! regular file within the text-size limit (a FIFO would block, a device or a huge file
//! would exhaust the memory), and [`parse_sets`] (the fuzz target's entry) bounds the
//! number of sets to [`MAX_SETS`].

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The most sets one file may hold: far above any sweep one machine or Slurm array runs
/// (each set is a child process), far below what would exhaust the memory.
pub const MAX_SETS: usize = 1_000_000;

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
/// one and at most [`MAX_SETS`] rows, names usable as file names and unique.
pub fn parse_sets(text: &str, path: &Path) -> Result<Vec<Set>> {
    let bad = |problem: String| Error::Sets {
        path: PathBuf::from(path),
        problem,
    };
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .map(|h| h.trim().to_owned())
        .collect();
    let mut sets = Vec::new();
    for (index, record) in reader.records().enumerate() {
        let row = index + 1;
        if row > MAX_SETS {
            return Err(bad(format!(
                "more than {MAX_SETS} parameter sets (the most one batch runs)"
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
    fn the_number_of_sets_is_bounded() {
        let mut text = String::from("a.k\n");
        for _ in 0..MAX_SETS {
            text.push_str("1\n");
        }
        assert_eq!(sets_of(&text).unwrap().len(), MAX_SETS);
        text.push_str("1\n");
        let e = sets_of(&text).unwrap_err();
        assert!(e.contains("more than 1000000 parameter sets"), "{e}");
    }
}
