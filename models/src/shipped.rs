//! What an exported controller FMU ships besides its model, and how its GUID says so.
//!
//! The controller's binary checks the GUID at `fmi2Instantiate` and its start values are
//! compiled in, so an FMU that ships another model or other feedback settings cannot
//! change either. Instead it ships its start values as a resource
//! (`resources/defaults.json`, applied by the export layer at instantiation), and
//! its GUID is derived from the binary's built-in GUID and the bytes of every resource
//! ([`derived_guid`]).
//! The exporter computes that GUID from the files it packs; the controller recomputes it
//! from its unpacked resources folder ([`resource_files`]) and accepts it, so an FMU whose
//! resources were changed after export is refused like any other GUID mismatch, and two
//! exports that ship different content have different GUIDs.

use std::path::Path;

use sha2::{Digest, Sha256};

/// The GUID of an FMU whose binary has the GUID `builtin` and which ships `resources`
/// (path relative to `resources/` with `/` separators, bytes; any order): the SHA-256 of
/// both, shaped like a UUID. Any change of a resource's name or bytes changes it.
pub fn derived_guid(builtin: &str, resources: &[(String, Vec<u8>)]) -> String {
    let mut files: Vec<&(String, Vec<u8>)> = resources.iter().collect();
    files.sort_by(|a, b| a.0.cmp(&b.0));
    let mut h = Sha256::new();
    h.update(b"pgnn-fmu derived GUID 1\0");
    h.update(builtin.as_bytes());
    h.update([0]);
    for (name, bytes) in files {
        h.update((name.len() as u64).to_le_bytes());
        h.update(name.as_bytes());
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    }
    let hex: String = h
        .finalize()
        .iter()
        .take(16)
        .map(|b| format!("{b:02x}"))
        .collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Deepest folder nesting [`resource_files`] descends into.
const MAX_DEPTH: usize = 16;

/// Every regular file under `dir` (an unpacked `resources/` folder) as (path relative to
/// `dir` with `/` separators, bytes), sorted by path. Symbolic links to folders are not
/// followed; a file name that is not UTF-8 is an error.
pub fn resource_files(dir: &Path) -> std::io::Result<Vec<(String, Vec<u8>)>> {
    let mut files = Vec::new();
    collect(dir, "", 0, &mut files)?;
    files.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(files)
}

fn collect(
    dir: &Path,
    prefix: &str,
    depth: usize,
    files: &mut Vec<(String, Vec<u8>)>,
) -> std::io::Result<()> {
    if depth > MAX_DEPTH {
        return Err(std::io::Error::other(format!(
            "{} is nested more than {MAX_DEPTH} folders deep",
            dir.display()
        )));
    }
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry
            .file_name()
            .into_string()
            .map_err(|n| std::io::Error::other(format!("resource name {n:?} is not UTF-8")))?;
        let path = format!("{prefix}{name}");
        let kind = entry.file_type()?;
        if kind.is_dir() {
            collect(&entry.path(), &format!("{path}/"), depth + 1, files)?;
        } else if std::fs::metadata(entry.path())?.is_file() {
            files.push((path, std::fs::read(entry.path())?));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files() -> Vec<(String, Vec<u8>)> {
        vec![
            ("feedforward.json".into(), b"{\"kind\": \"none\"}".to_vec()),
            ("defaults.json".into(), b"{}".to_vec()),
        ]
    }

    #[test]
    fn the_guid_depends_on_every_byte_and_name_but_not_on_the_order() {
        let base = derived_guid("{built-in}", &files());
        assert_eq!(base.len(), 38);
        assert!(base.starts_with('{') && base.ends_with('}'));
        let mut reversed = files();
        reversed.reverse();
        assert_eq!(derived_guid("{built-in}", &reversed), base);
        assert_ne!(derived_guid("{other}", &files()), base);
        let mut byte = files();
        byte[1].1[0] = b'[';
        assert_ne!(derived_guid("{built-in}", &byte), base);
        let mut renamed = files();
        renamed[0].0 = "feedforward2.json".into();
        assert_ne!(derived_guid("{built-in}", &renamed), base);
        // Moving bytes between two files changes it too (lengths are hashed).
        let moved = vec![
            ("a".to_string(), b"xy".to_vec()),
            ("b".to_string(), b"z".to_vec()),
        ];
        let moved2 = vec![
            ("a".to_string(), b"x".to_vec()),
            ("b".to_string(), b"yz".to_vec()),
        ];
        assert_ne!(derived_guid("g", &moved), derived_guid("g", &moved2));
    }

    #[test]
    fn the_folder_gives_what_the_archive_held() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        std::fs::write(dir.path().join("sub").join("x.txt"), b"x").unwrap();
        for (name, bytes) in files() {
            std::fs::write(dir.path().join(name), bytes).unwrap();
        }
        let read = resource_files(dir.path()).unwrap();
        let names: Vec<&str> = read.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["defaults.json", "feedforward.json", "sub/x.txt"]);
        let mut expected = files();
        expected.push(("sub/x.txt".into(), b"x".to_vec()));
        assert_eq!(derived_guid("g", &read), derived_guid("g", &expected));
    }
}
