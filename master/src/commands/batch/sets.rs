//! The sets file of `pgnn batch`: one parameter set per row, named by its `name` column
//! (or `set-<row>`); each name is a result file, so names must be usable and unique.

use std::collections::HashMap;
use std::path::Path;

/// One row of the sets file.
#[derive(Debug, Clone, PartialEq)]
pub struct Set {
    /// Its row in the file (1 = the first after the header): the order of `summary.csv`.
    pub row: usize,
    pub name: String,
    /// `component.variable` (or, for a single FMU, `variable`) and its value as text.
    pub values: Vec<(String, String)>,
}

pub fn read_sets(path: &Path) -> Result<Vec<Set>, Box<dyn std::error::Error>> {
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<String> = reader
        .headers()?
        .iter()
        .map(|h| h.trim().to_owned())
        .collect();
    let mut sets = Vec::new();
    for (index, record) in reader.records().enumerate() {
        let row = index + 1;
        let record = record.map_err(|e| format!("{}: {e}", path.display()))?;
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
            return Err(format!(
                "{}: row {row}: unusable name \"{}\"",
                path.display(),
                set.name
            )
            .into());
        }
        sets.push(set);
    }
    if sets.is_empty() {
        return Err(format!("{}: no parameter sets", path.display()).into());
    }
    // Each name is a result file: two sets of one name would write one CSV at once.
    let mut rows: HashMap<&str, usize> = HashMap::new();
    for set in &sets {
        if let Some(first) = rows.insert(&set.name, set.row) {
            return Err(format!(
                "{}: rows {first} and {} are both named \"{}\"; set names must be unique (each names a result file)",
                path.display(),
                set.row,
                set.name
            )
            .into());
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

    fn sets_of(text: &str) -> Result<Vec<Set>, String> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sets.csv");
        std::fs::write(&path, text).unwrap();
        read_sets(&path).map_err(|e| e.to_string())
    }

    #[test]
    fn rows_are_named_and_numbered() {
        let sets = sets_of("name,a.k,a.T\nlow,1,0.1\n,2,0.2\n").unwrap_err();
        assert!(sets.contains("row 2: unusable name"), "{sets}");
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
    }
}
