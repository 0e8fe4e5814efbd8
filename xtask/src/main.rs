//! `cargo xtask fmu`: builds the FMU cdylibs in release mode and packages
//! `target/fmu/ClmPlant.fmu` and `target/fmu/PgnnController.fmu` (with `fmu-package`),
//! and the loop of both as `target/fmu/ClmLoop.ssp` (with the study's loop topology).

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use pgnn_physics::trajectory::NOMINAL_CYCLE_DURATION;

mod package;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from)
}

fn build_cdylibs(root: &Path) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args([
            "build",
            "--release",
            "-p",
            "fmu-plant",
            "-p",
            "fmu-controller",
        ])
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build failed: {status}"))
    }
}

fn fmu(root: &Path) -> Result<(), String> {
    build_cdylibs(root)?;
    let target = target_dir(root);
    let out = target.join("fmu");
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let release = target.join("release");
    let plant = package::plant(&release, &out)?;
    let controller = package::controller(&release, &out)?;
    // The motor loop as a standard SSP system: one nominal back-and-forth motion.
    let ssp = out.join("ClmLoop.ssp");
    pgnn_study::ssp::write_clm_loop_ssp(&ssp, &plant, &controller, NOMINAL_CYCLE_DURATION)
        .map_err(|e| format!("cannot write {}: {e}", ssp.display()))?;
    for path in [plant, controller, ssp] {
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1);
    let result = match task.as_deref() {
        Some("fmu") => fmu(&workspace_root()),
        _ => Err("usage: cargo xtask fmu   (build and package target/fmu/*.fmu)".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
