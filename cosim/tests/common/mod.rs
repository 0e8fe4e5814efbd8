//! Test support: builds the C test FMU (`tests/c_fmu`) with the system C compiler and
//! packs FMU archives, good and deliberately broken ones.
#![allow(dead_code)]

pub mod mock;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The modelDescription of the C FMU, as shipped beside its source.
pub const FIRST_ORDER_XML: &str = include_str!("../c_fmu/modelDescription.xml");

fn work_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("pgnn-cosim-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `first_order.so`, compiled once per test binary.
pub fn first_order_binary() -> &'static Path {
    static BINARY: OnceLock<PathBuf> = OnceLock::new();
    BINARY.get_or_init(|| {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c_fmu/first_order.c");
        // One file per test binary (process), so parallel test binaries never race.
        let out = work_dir().join(format!("first_order-{}.so", std::process::id()));
        let status = Command::new("cc")
            .args([
                "-shared",
                "-fPIC",
                "-O2",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-fvisibility=hidden",
                "-o",
            ])
            .arg(&out)
            .arg(&src)
            .arg("-lm")
            .status()
            .expect("a C compiler `cc` on PATH");
        assert!(status.success(), "compiling {}", src.display());
        out
    })
}

/// Writes a `.fmu` zip: `modelDescription.xml` (if given), the binary at `binary_entry` (if
/// given), and a resource file.
pub fn pack(dest: &Path, xml: Option<&str>, binary: Option<(&str, &Path)>) -> PathBuf {
    let file = std::fs::File::create(dest).unwrap();
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default();
    if let Some(xml) = xml {
        zip.start_file("modelDescription.xml", options).unwrap();
        zip.write_all(xml.as_bytes()).unwrap();
    }
    if let Some((entry, path)) = binary {
        zip.start_file(entry, options.unix_permissions(0o755))
            .unwrap();
        zip.write_all(&std::fs::read(path).unwrap()).unwrap();
    }
    zip.start_file("resources/readme.txt", options).unwrap();
    zip.write_all(b"resources of the test FMU\n").unwrap();
    zip.finish().unwrap();
    dest.to_owned()
}

/// The C FMU as a proper `.fmu` in `dir`.
pub fn first_order_fmu(dir: &Path) -> PathBuf {
    first_order_fmu_named(dir, "FirstOrder.fmu")
}

pub fn first_order_fmu_named(dir: &Path, name: &str) -> PathBuf {
    pack(
        &dir.join(name),
        Some(FIRST_ORDER_XML),
        Some(("binaries/linux64/first_order.so", first_order_binary())),
    )
}

/// x(t) of the C FMU for constant input: k*u + (x0 - k*u) * exp(-t/T).
pub fn first_order_exact(k: f64, u: f64, t_const: f64, x0: f64, t: f64) -> f64 {
    k * u + (x0 - k * u) * (-t / t_const).exp()
}
