//! The FMI 2.0 C ABI is declared in this crate only, and the FMI 3.0 one in `fmi3-abi` only:
//! scans every `.rs` file of the workspace outside `fmi2-abi/`, `fmi3-abi/` and `target/` and
//! fails on an FMI declaration (of either version) of its own:
//!
//! - an `extern "C" fn(..)` pointer type of FMI shape (in a `type` alias or a struct field);
//! - a `#[repr(C)]` struct or enum of FMI shape;
//! - a type alias, struct or enum named like an FMI C type;
//! - a symbol name written as a string for a lookup: a byte or C string (`b"fmi2..`,
//!   `c"fmi3..`), a NUL-terminated one, one passed to a lookup (`get`, `sym!`, `symbol`,
//!   `has_symbol`, `exports`, `concat!`), or a table of names;
//! - a status number mapping (`3 => Status::Error`, `Status::Error => 3`, `Error = 3`) or an
//!   FMI enumerator or constant spelled as its number (`Fmi2Status(3)`, `Fmi3Status(3)`,
//!   `const FMI2_TRUE: .. = 1`, `const FMI3_TRUE: .. = true`).
//!
//! Names in messages (`"fmi2DoStep: illegal call sequence"`, `const F: &str = "fmi2DoStep"`)
//! are not lookups and pass; so do the `#[no_mangle] extern "C" fn fmi2DoStep(..)`
//! definitions of `fmu-export`'s export macro, which are the export itself. C sources (the
//! foreign test FMUs) are not scanned.

use std::path::{Path, PathBuf};

/// The folders of the two ABI crates, the only ones allowed to declare FMI types.
const ABI_CRATES: &[&str] = &["fmi2-abi", "fmi3-abi"];

/// Words that make a C signature or struct an FMI one.
const FMI_MARKERS: &[&str] = &[
    "Fmi",
    "fmi2",
    "fmi3",
    "c_void",
    "c_char",
    "c_int",
    "c_uint",
    "Component",
    "Status",
    "logger",
    "Logger",
    "Callback",
    "extern \"C\"",
];

/// Names an FMI C type has been given in this workspace or may be given.
const FMI_TYPE_NAMES: &[&str] = &[
    "Component",
    "ComponentEnvironment",
    "ValueReference",
    "RawStatus",
    "CallbackLogger",
    "CallbackFunctions",
    "FmuState",
    "InstanceEnvironment",
    "LogMessageCallback",
];

/// Calls that look a symbol up by name.
const LOOKUPS: &[&str] = &[
    ".get(",
    "get::<",
    "sym!(",
    "symbol(",
    "has_symbol(",
    "exports(",
    "concat!(",
    "dlsym",
    "GetProcAddress",
];

const STATUS_VARIANTS: &[&str] = &["Ok", "Warning", "Discard", "Error", "Fatal", "Pending"];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the workspace root")
        .to_path_buf()
}

/// Every `.rs` file under `dir`, skipping `target/`, hidden directories and, at the root,
/// the ABI crates.
fn rust_files(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if path.is_dir() {
            let skip = name == "target"
                || name.starts_with('.')
                || (dir == root && ABI_CRATES.contains(&name));
            if !skip {
                rust_files(root, &path, out);
            }
        } else if name.ends_with(".rs") {
            out.push(path);
        }
    }
}

/// The string literals of a line with the prefix (`b`, `c` or none) before each.
fn string_literals(line: &str) -> Vec<(String, String)> {
    let mut found = Vec::new();
    let bytes = line.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'"' {
            let prefix = if i > 0 && matches!(bytes[i - 1], b'b' | b'c') {
                (bytes[i - 1] as char).to_string()
            } else {
                String::new()
            };
            let mut j = i + 1;
            while j < bytes.len() && bytes[j] != b'"' {
                if bytes[j] == b'\\' {
                    j += 1;
                }
                j += 1;
            }
            let end = j.min(bytes.len());
            found.push((prefix, line[i + 1..end].to_owned()));
            i = end + 1;
        } else {
            i += 1;
        }
    }
    found
}

fn is_symbol(name: &str) -> bool {
    fmi2_abi::symbols::ALL
        .iter()
        .chain(fmi3_abi::symbols::ALL)
        .any(|s| s.to_bytes() == name.as_bytes())
}

/// The symbol literals of a line; a literal that is a symbol name followed by `\0` counts.
fn symbol_literals(line: &str) -> Vec<(String, String)> {
    string_literals(line)
        .into_iter()
        .filter(|(_, s)| is_symbol(s.trim_end_matches("\\0")))
        .collect()
}

/// Whether a line is only a symbol literal with its comma: an entry of a table of names.
fn is_table_entry(line: &str) -> bool {
    let t = line.trim().trim_end_matches(',');
    t.len() > 2 && t.starts_with('"') && t.ends_with('"') && is_symbol(&t[1..t.len() - 1])
}

/// The text of an item from `first` (its first line, or the rest of it) on, through
/// `following`, until parentheses or braces close again (with the rest of that line, e.g. a
/// return type) or a `;` ends it; at most 40 lines.
fn item_span(first: &str, following: &[&str]) -> String {
    let mut span = String::new();
    let mut depth = 0i32;
    let mut opened = false;
    for line in std::iter::once(&first).chain(following.iter()).take(40) {
        for ch in line.chars() {
            match ch {
                '(' | '{' => {
                    depth += 1;
                    opened = true;
                }
                ')' | '}' => depth -= 1,
                ';' if depth == 0 => return span,
                _ => {}
            }
            if opened && depth == 0 {
                span.push_str(line);
                return span;
            }
        }
        span.push_str(line);
        span.push('\n');
    }
    span
}

/// The item that the attribute lines before `lines[from]` belong to (further attributes
/// and doc comments skipped).
fn attributed_item(lines: &[&str], from: usize) -> String {
    let start = (from..lines.len())
        .find(|&i| {
            let t = lines[i].trim_start();
            !(t.starts_with("#[") || t.starts_with("//"))
        })
        .unwrap_or(lines.len());
    match lines.get(start) {
        Some(first) => item_span(first, &lines[start + 1..]),
        None => String::new(),
    }
}

fn has_fmi_marker(text: &str) -> bool {
    FMI_MARKERS.iter().any(|m| text.contains(m))
}

/// `Error = 3,`: an enum variant of a status with its C number.
fn status_discriminant(code: &str) -> bool {
    let Some((left, right)) = code.trim_end_matches(',').split_once('=') else {
        return false;
    };
    let right = right.trim();
    STATUS_VARIANTS.contains(&left.trim())
        && right.len() == 1
        && right.starts_with(|c: char| ('0'..='5').contains(&c))
}

/// `const FMI2_TRUE: Fmi2Boolean = 1;`, `const FMI3_TRUE: Fmi3Boolean = true;`: an FMI
/// constant given its value.
fn fmi_constant(code: &str) -> bool {
    (code.contains("const FMI2_") || code.contains("const FMI3_"))
        && code.rsplit('=').next().is_some_and(|v| {
            let v = v.trim();
            v.starts_with(|c: char| c.is_ascii_digit() || c == '-')
                || v.starts_with("true")
                || v.starts_with("false")
        })
}

/// `3 => Status::Error` or `Status::Error => 3`.
fn maps_status_numbers(code: &str) -> bool {
    let Some((left, right)) = code.split_once("=>") else {
        return false;
    };
    let (left, right) = (left.trim(), right.trim());
    let number = |s: &str| {
        let s = s.trim_start_matches('-');
        !s.is_empty() && s.chars().all(|c| c.is_ascii_digit())
    };
    let status = |s: &str| {
        STATUS_VARIANTS.iter().any(|v| {
            s.contains(&format!("Status::{v}"))
                || s.contains(&format!("Status::{}", v.to_uppercase()))
        })
    };
    let first_token = |s: &str| {
        s.split(|c: char| c == ',' || c == '|' || c.is_whitespace())
            .next()
            .unwrap_or("")
            .to_owned()
    };
    (number(&first_token(left)) && status(right)) || (status(left) && number(&first_token(right)))
}

/// `Fmi2Status(3)`, `Fmi2StatusKind(2)`, `Fmi3DependencyKind(5)`: an enumerator by its
/// number.
fn enumerator_by_number(code: &str) -> bool {
    [
        "Fmi2Status(",
        "Fmi2StatusKind(",
        "Fmi2Type(",
        "Fmi3Status(",
        "Fmi3DependencyKind(",
        "Fmi3IntervalQualifier(",
    ]
    .iter()
    .any(|t| {
        code.match_indices(t)
            .any(|(at, _)| code[at + t.len()..].starts_with(|c: char| ('0'..='5').contains(&c)))
    })
}

/// The name declared by `type X`, `struct X` or `enum X` on this line, if any.
fn declared_name<'a>(code: &'a str, keyword: &str) -> Option<&'a str> {
    let at = code.find(&format!("{keyword} "))?;
    let before = code[..at].trim_end();
    if !(before.is_empty() || before.ends_with("pub") || before.ends_with(')')) {
        return None;
    }
    code[at + keyword.len() + 1..]
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .next()
}

/// An FMI C type's name: `Fmi2*` for any declaration, the shorter names only for aliases
/// (a `struct Component` of an SSP is not a C type).
fn is_fmi_type_name(keyword: &str, name: &str) -> bool {
    name.starts_with("Fmi2")
        || name.starts_with("fmi2")
        || name.starts_with("Fmi3")
        || name.starts_with("fmi3")
        || (keyword == "type" && (name.starts_with("Fmi") || FMI_TYPE_NAMES.contains(&name)))
}

/// The findings of one file, as `line: what: code`.
fn scan(text: &str) -> Vec<String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut findings = Vec::new();
    let mut note = |n: usize, what: &str| {
        findings.push(format!("{}: {what}: {}", n + 1, lines[n].trim()));
    };
    for (n, line) in lines.iter().enumerate() {
        let code = line.trim_start();
        if code.starts_with("//") {
            continue;
        }
        if let Some(at) = line.find("extern \"C\" fn(") {
            let signature = &line[at + "extern \"C\" fn".len()..];
            if has_fmi_marker(&item_span(signature, &lines[n + 1..])) {
                note(n, "an FMI C function-pointer type");
            }
        }
        if code.starts_with("#[repr(C)]") && has_fmi_marker(&attributed_item(&lines, n + 1)) {
            note(n, "a #[repr(C)] FMI type");
        }
        for keyword in ["type", "struct", "enum"] {
            if declared_name(code, keyword).is_some_and(|name| is_fmi_type_name(keyword, name)) {
                note(n, "an FMI C type declared");
            }
        }
        let literals = symbol_literals(code);
        if literals
            .iter()
            .any(|(prefix, s)| !prefix.is_empty() || s.ends_with("\\0"))
        {
            note(n, "a symbol name as a byte, C or NUL-terminated string");
        } else if !literals.is_empty() && LOOKUPS.iter().any(|l| code.contains(l)) {
            note(n, "a symbol name passed to a lookup");
        } else if literals.len() >= 2
            || (is_table_entry(line)
                && (n > 0 && is_table_entry(lines[n - 1])
                    || lines.get(n + 1).is_some_and(|l| is_table_entry(l))))
        {
            note(n, "a table of symbol names");
        }
        if maps_status_numbers(code) {
            note(n, "a status number mapping");
        }
        if status_discriminant(code) {
            note(n, "a status enum with the C numbers");
        }
        if enumerator_by_number(code) {
            note(n, "an FMI enumerator spelled as its number");
        }
        if fmi_constant(code) {
            note(n, "an FMI constant declared");
        }
    }
    findings
}

#[test]
fn no_fmi_declaration_outside_the_abi_crate() {
    let root = workspace_root();
    let mut files = Vec::new();
    rust_files(&root, &root, &mut files);
    assert!(
        files.len() > 50,
        "scanned only {} files under {}",
        files.len(),
        root.display()
    );
    let mut report = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let rel = file
            .strip_prefix(&root)
            .unwrap_or(file)
            .display()
            .to_string();
        report.extend(scan(&text).into_iter().map(|f| format!("{rel}:{f}")));
    }
    assert!(
        report.is_empty(),
        "FMI declarations outside fmi2-abi and fmi3-abi (declare them there and use them \
         from it):\n{}",
        report.join("\n")
    );
}

/// The scanner itself: each rule fires on what it is for and not on messages.
#[test]
fn the_scanner_finds_each_kind_of_declaration_and_passes_messages() {
    let flagged = |code: &str| !scan(code).is_empty();
    assert!(flagged(
        "type DoStep = unsafe extern \"C\" fn(Component, f64) -> RawStatus;"
    ));
    assert!(flagged(
        "struct F {\n    pub do_step: unsafe extern \"C\" fn(\n        Fmi2Component,\n    ) -> Fmi2Status,\n}"
    ));
    assert!(flagged(
        "#[repr(C)]\npub struct Callbacks {\n    logger: *mut c_void,\n}"
    ));
    assert!(flagged("pub type FmiReal = f64;"));
    assert!(flagged("pub enum Fmi2Status {"));
    assert!(flagged("let s = lib.get(b\"fmi2DoStep\\0\");"));
    assert!(flagged("do_step: sym!(\"fmi2DoStep\"),"));
    assert!(flagged("symbol(lib, path, \"fmi2DoStep\")?,"));
    assert!(flagged(
        "const NAMES: &[&str] = &[\n    \"fmi2GetReal\",\n    \"fmi2SetReal\",\n];"
    ));
    assert!(flagged("3 => Status::Error,"));
    assert!(flagged("Status::Error => 3,"));
    assert!(flagged("    Error = 3,"));
    assert!(flagged("let s = Fmi2Status(3);"));
    assert!(flagged("pub const FMI2_TRUE: FmiBoolean = 1;"));
    assert!(flagged(
        "type DoStep3 = unsafe extern \"C\" fn(*mut c_void, f64, f64, bool) -> c_int;"
    ));
    assert!(flagged("pub type Fmi3Float64 = f64;"));
    assert!(flagged("let s = lib.get(b\"fmi3DoStep\\0\");"));
    assert!(flagged("do_step: sym!(\"fmi3DoStep\"),"));
    assert!(flagged("let s = Fmi3Status(3);"));
    assert!(flagged("pub const FMI3_TRUE: bool = true;"));
    assert!(flagged("pub type InstanceEnvironment = *mut c_void;"));

    assert!(!flagged("const F: &str = \"fmi2DoStep\";"));
    assert!(!flagged("const G: &str = \"fmi3DoStep\";"));
    assert!(!flagged(
        "#[unsafe(no_mangle)]\npub unsafe extern \"C\" fn fmi3DoStep(i: Fmi3Instance) -> Fmi3Status {"
    ));
    assert!(!flagged("assert_eq!(s, Fmi3Status::DISCARD);"));
    assert!(!flagged(
        "self.require(\n    \"fmi2EnterInitializationMode\",\n    &[InstanceState::Instantiated],\n)?;"
    ));
    assert!(!flagged("format!(\"fmi2DoStep(t={t}, h={h})\")"));
    assert!(!flagged(
        "#[unsafe(no_mangle)]\npub unsafe extern \"C\" fn fmi2DoStep(c: Fmi2Component) -> Fmi2Status {"
    ));
    assert!(!flagged(
        "type Map = std::collections::HashMap<String, f64>;"
    ));
    assert!(!flagged("Err(UnknownStatus(n)) => write!(f, \"{n}\"),"));
    assert!(!flagged(
        "assert_eq!(inst.step(0.0, 0.1), Fmi2Status::ERROR);"
    ));
    assert!(!flagged("let t: extern \"C\" fn(f64) -> f64 = cos;"));
    assert!(!flagged("    Error = 1 << 5,"));
}
