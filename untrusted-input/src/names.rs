//! Names that come from an archive or a model description and become paths.

/// Checks a zip entry name: relative, `/`-separated, every part a plain name. Refused:
/// empty names and parts (`a//b`), `.` and `..`, a leading `/` or drive (`C:`), a
/// backslash (a separator on Windows, so `..\x` would escape there) and NUL. A folder
/// entry's one trailing `/` is allowed.
pub fn check_entry_name(name: &str) -> Result<(), String> {
    let path = name.strip_suffix('/').unwrap_or(name);
    if path.is_empty() {
        return Err("the name is empty".into());
    }
    if path.contains('\0') {
        return Err("the name holds a NUL character".into());
    }
    if path.contains('\\') {
        return Err("the name holds a backslash".into());
    }
    if path.starts_with('/') {
        return Err("the name is an absolute path".into());
    }
    let first = path.split('/').next().unwrap_or("");
    if first.len() >= 2 && first.as_bytes()[1] == b':' && first.as_bytes()[0].is_ascii_alphabetic()
    {
        return Err("the name starts with a drive letter".into());
    }
    for part in path.split('/') {
        match part {
            "" => return Err("the name has an empty part (//)".into()),
            "." | ".." => return Err(format!("the name has a \"{part}\" part")),
            _ => {}
        }
    }
    Ok(())
}

/// Checks a name that must stay one file name inside a folder (an FMU's
/// `modelIdentifier`, which names `binaries/<platform>/<modelIdentifier>.so`): non-empty,
/// no `/`, backslash or NUL, not `.` or `..`.
pub fn check_file_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("it is empty".into());
    }
    if name.contains(['/', '\\']) {
        return Err("it holds a path separator".into());
    }
    if name.contains('\0') {
        return Err("it holds a NUL character".into());
    }
    if name == "." || name == ".." {
        return Err(format!("\"{name}\" names a folder"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names_must_be_plain_relative_paths() {
        for ok in [
            "modelDescription.xml",
            "binaries/linux64/x.so",
            "resources/",
            "a/b.c/",
        ] {
            assert_eq!(check_entry_name(ok), Ok(()), "{ok}");
        }
        for (bad, why) in [
            ("", "empty"),
            ("/etc/passwd", "absolute"),
            ("../x", "\"..\" part"),
            ("a/../../x", "\"..\" part"),
            ("./a", "\".\" part"),
            ("a//b", "empty part"),
            ("..\\x", "backslash"),
            ("C:/x", "drive letter"),
            ("a\0b", "NUL"),
        ] {
            let err = check_entry_name(bad).unwrap_err();
            assert!(err.contains(why), "{bad:?}: {err}");
        }
    }

    #[test]
    fn file_names_hold_no_path() {
        assert_eq!(check_file_name("first_order"), Ok(()));
        assert!(check_file_name("").unwrap_err().contains("empty"));
        assert!(
            check_file_name("../evil")
                .unwrap_err()
                .contains("separator")
        );
        assert!(check_file_name("a\\b").unwrap_err().contains("separator"));
        assert!(check_file_name("..").unwrap_err().contains("folder"));
        assert!(check_file_name("a\0").unwrap_err().contains("NUL"));
    }
}
