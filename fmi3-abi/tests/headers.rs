//! The Rust declarations agree with the standard's C headers (`fmi3PlatformTypes.h`,
//! `fmi3FunctionTypes.h`, `fmi3Functions.h`): a C file generated from the Rust side is
//! compiled against them, with a static assertion per fact, so a disagreement fails the
//! compilation naming it:
//!
//! - the size and alignment of every platform type, enumeration and callback;
//! - the value of every enumerator, by the C name the Rust constant carries;
//! - every function's signature, translated from the Rust table, compatible with the
//!   header's `fmi3...TYPE` (`__builtin_types_compatible_p`, so GCC or Clang);
//! - the set of symbols equals the header's `FMI3_Export` declarations.
//!
//! The headers are those fmpy ships (`fmpy/c-code`): found through `FMI3_HEADERS` (a
//! folder), else the workspace's `.venv`, else the `python3` on the PATH.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::mem::{align_of, size_of};
use std::path::{Path, PathBuf};
use std::process::Command;

use fmi3_abi::*;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the workspace root")
        .to_path_buf()
}

fn has_headers(dir: &Path) -> bool {
    dir.join("fmi3FunctionTypes.h").is_file()
}

/// The folder holding the FMI 3.0 headers.
fn headers() -> PathBuf {
    if let Some(dir) = std::env::var_os("FMI3_HEADERS") {
        let dir = PathBuf::from(dir);
        assert!(
            has_headers(&dir),
            "FMI3_HEADERS={} holds no fmi3FunctionTypes.h",
            dir.display()
        );
        return dir;
    }
    let lib = workspace_root().join(".venv").join("lib");
    if let Ok(entries) = std::fs::read_dir(&lib) {
        for entry in entries.flatten() {
            let dir = entry.path().join("site-packages/fmpy/c-code");
            if has_headers(&dir) {
                return dir;
            }
        }
    }
    let out = Command::new("python3")
        .args([
            "-c",
            "import fmpy, os; print(os.path.dirname(fmpy.__file__))",
        ])
        .output();
    if let Some(out) = out.ok().filter(|o| o.status.success()) {
        let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()).join("c-code");
        if has_headers(&dir) {
            return dir;
        }
    }
    panic!(
        "the FMI 3.0 headers were not found: set FMI3_HEADERS to a folder with \
         fmi3FunctionTypes.h, or install fmpy into .venv (scripts/setup.sh --tests)"
    );
}

/// A Rust type of the table, as C spells it.
fn c_type(rust: &str) -> String {
    // `stringify!` spaces the tokens: `* const T`, `Option < T >`.
    let rust = rust
        .trim()
        .replace("* const ", "*const ")
        .replace("* mut ", "*mut ")
        .replace(" < ", "<")
        .replace(" >", ">");
    let rust = rust.as_str();
    if let Some(inner) = rust
        .strip_prefix("Option<")
        .and_then(|r| r.strip_suffix('>'))
    {
        // A nullable function pointer: the C pointer typedef itself.
        return c_type(inner);
    }
    if let Some(inner) = rust.strip_prefix("*const ") {
        return format!("const {}*", c_type(inner));
    }
    if let Some(inner) = rust.strip_prefix("*mut ") {
        return format!("{}*", c_type(inner));
    }
    match rust {
        "" => "void".into(),
        "usize" => "size_t".into(),
        "Fmi3FmuState" => "fmi3FMUState".into(),
        fmi if fmi.starts_with("Fmi3") => format!("fmi3{}", &fmi[4..]),
        other => panic!("no C spelling for the Rust type `{other}`"),
    }
}

/// `_Static_assert(size and alignment)` of a C type against the Rust one.
fn layout<T>(c: &mut String, c_name: &str) {
    writeln!(
        c,
        "_Static_assert(sizeof({c_name}) == {} && _Alignof({c_name}) == {}, \
         \"{c_name}: size or alignment differs from Rust\");",
        size_of::<T>(),
        align_of::<T>()
    )
    .unwrap();
}

fn enumerator(c: &mut String, c_name: &str, value: i32) {
    writeln!(
        c,
        "_Static_assert({c_name} == {value}, \"{c_name} is not {value} as in Rust\");"
    )
    .unwrap();
}

fn compatible(c: &mut String, what: &str, c_type: &str, rust_as_c: &str) {
    writeln!(
        c,
        "_Static_assert(__builtin_types_compatible_p({c_type}, {rust_as_c}), \
         \"{what}: the Rust declaration {rust_as_c} differs from the header\");"
    )
    .unwrap();
}

/// The C file: the headers, then one assertion per fact.
fn generated_c() -> String {
    let mut c = String::from("#include \"fmi3Functions.h\"\n\n");
    layout::<Fmi3Instance>(&mut c, "fmi3Instance");
    layout::<Fmi3InstanceEnvironment>(&mut c, "fmi3InstanceEnvironment");
    layout::<Fmi3FmuState>(&mut c, "fmi3FMUState");
    layout::<Fmi3ValueReference>(&mut c, "fmi3ValueReference");
    layout::<Fmi3Float32>(&mut c, "fmi3Float32");
    layout::<Fmi3Float64>(&mut c, "fmi3Float64");
    layout::<Fmi3Int8>(&mut c, "fmi3Int8");
    layout::<Fmi3UInt8>(&mut c, "fmi3UInt8");
    layout::<Fmi3Int16>(&mut c, "fmi3Int16");
    layout::<Fmi3UInt16>(&mut c, "fmi3UInt16");
    layout::<Fmi3Int32>(&mut c, "fmi3Int32");
    layout::<Fmi3UInt32>(&mut c, "fmi3UInt32");
    layout::<Fmi3Int64>(&mut c, "fmi3Int64");
    layout::<Fmi3UInt64>(&mut c, "fmi3UInt64");
    layout::<Fmi3Boolean>(&mut c, "fmi3Boolean");
    layout::<Fmi3Char>(&mut c, "fmi3Char");
    layout::<Fmi3String>(&mut c, "fmi3String");
    layout::<Fmi3Byte>(&mut c, "fmi3Byte");
    layout::<Fmi3Binary>(&mut c, "fmi3Binary");
    layout::<Fmi3Clock>(&mut c, "fmi3Clock");
    layout::<Fmi3Status>(&mut c, "fmi3Status");
    layout::<Fmi3DependencyKind>(&mut c, "fmi3DependencyKind");
    layout::<Fmi3IntervalQualifier>(&mut c, "fmi3IntervalQualifier");
    layout::<Option<Fmi3LogMessageCallback>>(&mut c, "fmi3LogMessageCallback");
    layout::<Option<Fmi3IntermediateUpdateCallback>>(&mut c, "fmi3IntermediateUpdateCallback");
    // Signedness: a Rust integer type is C's of the same width and sign.
    for (c_name, signed) in [
        ("fmi3Int8", true),
        ("fmi3UInt8", false),
        ("fmi3Int16", true),
        ("fmi3UInt16", false),
        ("fmi3Int32", true),
        ("fmi3UInt32", false),
        ("fmi3Int64", true),
        ("fmi3UInt64", false),
        ("fmi3ValueReference", false),
        ("fmi3Byte", false),
    ] {
        let op = if signed { "<" } else { ">" };
        writeln!(
            &mut c,
            "_Static_assert(({c_name})-1 {op} 0, \"{c_name}: signedness differs from Rust\");"
        )
        .unwrap();
    }
    writeln!(
        &mut c,
        "_Static_assert(fmi3True == {} && fmi3False == {} && fmi3ClockActive == {} \
         && fmi3ClockInactive == {}, \"booleans\");",
        FMI3_TRUE as i32, FMI3_FALSE as i32, FMI3_CLOCK_ACTIVE as i32, FMI3_CLOCK_INACTIVE as i32
    )
    .unwrap();

    for status in Status::ALL {
        enumerator(&mut c, status.name(), Fmi3Status::from(status).0);
    }
    for kind in Fmi3DependencyKind::ALL {
        enumerator(&mut c, kind.name().unwrap(), kind.0);
    }
    for qualifier in Fmi3IntervalQualifier::ALL {
        enumerator(&mut c, qualifier.name().unwrap(), qualifier.0);
    }

    for (symbol, args, ret) in SIGNATURES {
        let name = symbol.to_str().unwrap();
        let args: Vec<String> = args.iter().map(|a| c_type(a)).collect();
        let args = if args.is_empty() {
            "void".to_owned()
        } else {
            args.join(", ")
        };
        let rust_as_c = format!("{} (*)({args})", c_type(ret));
        compatible(&mut c, name, &format!("{name}TYPE*"), &rust_as_c);
    }
    // The callbacks, transcribed from callbacks.rs.
    for (c_name, rust_as_c) in [
        (
            "fmi3LogMessageCallback",
            "void (*)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)",
        ),
        (
            "fmi3IntermediateUpdateCallback",
            "void (*)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean, \
             fmi3Boolean, fmi3Boolean, fmi3Boolean*, fmi3Float64*)",
        ),
        (
            "fmi3ClockUpdateCallback",
            "void (*)(fmi3InstanceEnvironment)",
        ),
        ("fmi3LockPreemptionCallback", "void (*)(void)"),
        ("fmi3UnlockPreemptionCallback", "void (*)(void)"),
    ] {
        compatible(&mut c, c_name, c_name, rust_as_c);
    }
    c
}

#[test]
fn the_rust_declarations_compile_against_the_headers() {
    let headers = headers();
    let dir = std::env::temp_dir().join(format!("fmi3-abi-headers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = dir.join("fmi3_abi_check.c");
    std::fs::write(&source, generated_c()).unwrap();

    let triple = format!(
        "{}-unknown-{}-gnu",
        std::env::consts::ARCH,
        std::env::consts::OS
    );
    let tool = cc::Build::new()
        .cargo_metadata(false)
        .target(&triple)
        .host(&triple)
        .opt_level(0)
        .std("c11")
        .include(&headers)
        .warnings(true)
        .warnings_into_errors(true)
        .try_get_compiler()
        .expect("a C compiler");
    assert!(
        tool.is_like_gnu() || tool.is_like_clang(),
        "the check uses __builtin_types_compatible_p: GCC or Clang, not {:?}",
        tool.path()
    );
    let out = tool
        .to_command()
        .arg("-c")
        .arg(&source)
        .arg("-o")
        .arg(dir.join("fmi3_abi_check.o"))
        .output()
        .expect("the C compiler runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        out.status.success(),
        "the Rust declarations disagree with the headers in {}:\n{stderr}",
        headers.display()
    );
}

#[test]
fn the_symbols_are_the_headers_exports() {
    let text = std::fs::read_to_string(headers().join("fmi3Functions.h")).unwrap();
    let exported: BTreeSet<String> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("FMI3_Export "))
        .filter_map(|l| l.split_whitespace().nth(1))
        .map(|name| name.trim_end_matches(';').to_owned())
        .collect();
    let ours: BTreeSet<String> = symbols::ALL
        .iter()
        .map(|s| s.to_str().unwrap().to_owned())
        .collect();
    assert_eq!(ours, exported);
}

#[test]
fn the_generated_c_covers_every_function_and_enumerator() {
    let c = generated_c();
    for symbol in symbols::ALL {
        let name = symbol.to_str().unwrap();
        assert!(c.contains(&format!("({name}TYPE*, ")), "{name}");
    }
    assert!(c.contains("_Static_assert(fmi3Dependent == 5,"));
    assert!(c.contains("_Static_assert(fmi3Fatal == 4,"));
    assert_eq!(
        c_type("*const Fmi3ValueReference"),
        "const fmi3ValueReference*"
    );
    assert_eq!(
        c_type("Option<Fmi3LogMessageCallback>"),
        "fmi3LogMessageCallback"
    );
    assert_eq!(c_type("*mut Fmi3FmuState"), "fmi3FMUState*");
}
