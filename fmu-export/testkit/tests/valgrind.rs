//! The soak example (`examples/c_api_soak.rs`: both FMUs instantiated, initialized, stepped
//! 10,000 times, terminated, freed) under valgrind: no memory errors, no definite or
//! indirect leaks. Skipped, with a notice, where valgrind is not installed.

use std::path::PathBuf;
use std::process::Command;

/// The example binary: `target/<profile>/examples/c_api_soak`, which `cargo test` builds
/// with the tests; built here if a filtered run did not.
fn soak_binary() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
    let bin = profile_dir
        .join("examples")
        .join(format!("c_api_soak{}", std::env::consts::EXE_SUFFIX));
    if !bin.exists() {
        let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
        cmd.args(["build", "-p", "fmi2-testkit", "--example", "c_api_soak"])
            .env("CARGO_TARGET_DIR", profile_dir.parent().unwrap());
        if profile_dir.file_name().is_some_and(|p| p == "release") {
            cmd.arg("--release");
        }
        assert!(
            cmd.status().unwrap().success(),
            "building the soak example failed"
        );
    }
    bin
}

#[test]
fn soak_of_both_fmus_is_clean_under_valgrind() {
    if Command::new("valgrind").arg("--version").output().is_err() {
        println!("NOTICE: valgrind is not installed; skipping the memory check of the FMUs");
        return;
    }
    let out = Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=42",
        ])
        .arg(soak_binary())
        .args(["both", "10000"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(0),
        "valgrind failed:\n{stdout}\n{stderr}"
    );
    assert!(stderr.contains("ERROR SUMMARY: 0 errors"), "{stderr}");
    assert!(
        stdout.contains("ClmPlant: 10000 steps") && stdout.contains("PgnnController: 10000 steps"),
        "{stdout}"
    );
}
