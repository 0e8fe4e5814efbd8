//! What an exported controller FMU ships besides its model, and how its GUID says so.
//!
//! The controller's binary checks the GUID at `fmi2Instantiate` and its start values are
//! compiled in, so an FMU that ships another model or other feedback settings cannot
//! change either. Instead it ships its feedback start values as a resource
//! ([`DEFAULTS_FILE`], read by the controller at instantiation), and its GUID is derived
//! from the binary's built-in GUID and the bytes of every resource ([`derived_guid`]).
//! The exporter computes that GUID from the files it packs; the controller recomputes it
//! from its unpacked resources folder ([`resource_files`]) and accepts it, so an FMU whose
//! resources were changed after export is refused like any other GUID mismatch, and two
//! exports that ship different content have different GUIDs.

use std::path::Path;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The file in `resources/` with the feedback start values of an exported controller.
pub const DEFAULTS_FILE: &str = "defaults.json";

/// The controller FMU's start values an export ships (`resources/defaults.json`),
/// named as the FMU's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerDefaults {
    /// Feedback gain [N/m] (`fb_gain`).
    pub fb_gain: f64,
    /// Feedback bandwidth \[Hz\] (`fb_bandwidth`).
    pub fb_bandwidth: f64,
}

impl ControllerDefaults {
    /// The file's text; numbers read back bit for bit.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("two numbers serialize")
    }

    /// Parses the file's bytes, refusing unknown fields and non-finite or non-positive
    /// values with the reason.
    pub fn from_json(bytes: &[u8]) -> Result<Self, String> {
        let d: Self = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
        for (name, value) in [("fb_gain", d.fb_gain), ("fb_bandwidth", d.fb_bandwidth)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("{name} = {value} must be finite and > 0"));
            }
        }
        Ok(d)
    }

    /// The defaults shipped in `resources`, `None` when the folder has no
    /// [`DEFAULTS_FILE`].
    pub fn read(resources: &Path) -> Result<Option<Self>, String> {
        let path = resources.join(DEFAULTS_FILE);
        match std::fs::read(&path) {
            Ok(bytes) => Self::from_json(&bytes)
                .map(Some)
                .map_err(|e| format!("malformed {}: {e}", path.display())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(format!("cannot read {}: {e}", path.display())),
        }
    }
}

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
            (DEFAULTS_FILE.into(), b"{}".to_vec()),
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
        assert_eq!(names, [DEFAULTS_FILE, "feedforward.json", "sub/x.txt"]);
        let mut expected = files();
        expected.push(("sub/x.txt".into(), b"x".to_vec()));
        assert_eq!(derived_guid("g", &read), derived_guid("g", &expected));
    }

    #[test]
    fn defaults_round_trip_and_bad_ones_are_refused() {
        let d = ControllerDefaults {
            fb_gain: 2105.5472066,
            fb_bandwidth: 5.0,
        };
        assert_eq!(ControllerDefaults::from_json(d.to_json().as_bytes()), Ok(d));
        let err = |s: &str| ControllerDefaults::from_json(s.as_bytes()).unwrap_err();
        assert!(err("{\"fb_gain\": 1, \"fb_bandwidth\": 0}").contains("fb_bandwidth = 0"));
        assert!(err("{\"fb_gain\": 1}").contains("fb_bandwidth"));
        assert!(err("{\"fb_gain\": 1, \"fb_bandwidth\": 5, \"x\": 1}").contains("unknown field"));
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(ControllerDefaults::read(dir.path()), Ok(None));
        std::fs::write(dir.path().join(DEFAULTS_FILE), d.to_json()).unwrap();
        assert_eq!(ControllerDefaults::read(dir.path()), Ok(Some(d)));
        std::fs::write(dir.path().join(DEFAULTS_FILE), "[").unwrap();
        assert!(
            ControllerDefaults::read(dir.path())
                .unwrap_err()
                .contains("malformed")
        );
    }
}
