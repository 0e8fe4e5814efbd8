//! `cargo xtask fmu [--platforms linux64,win64,aarch64]`: builds the FMU cdylibs in
//! release mode for each platform (default: this machine's) and packages
//! `target/fmu/ClmPlant.fmu` and `target/fmu/PgnnController.fmu` (with `fmu-package`),
//! and the loop of both as `target/fmu/ClmLoop.ssp` (with the study's loop topology).
//! linux64 and win64 binaries go side by side into those FMUs; aarch64 ones into the same
//! three files in `target/fmu/aarch64/` (see [`cross`] for why).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use pgnn_physics::trajectory::NOMINAL_CYCLE_DURATION;

mod cross;
mod package;

use cross::{Cdylib, Target};

/// The FMU cdylibs, plant first.
const CDYLIBS: [Cdylib; 2] = [
    Cdylib {
        package: "fmu-plant",
        lib_name: "fmu_plant",
    },
    Cdylib {
        package: "fmu-controller",
        lib_name: "fmu_controller",
    },
];

const USAGE: &str = "usage: cargo xtask fmu [--platforms linux64,win64,aarch64]   (build and package target/fmu/*.fmu; default: this machine's platform)";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from)
}

/// The FMUs of one folder: the plant's and the controller's binaries, by platform.
#[derive(Debug, Default)]
struct FmuSet {
    plant: Vec<(fmu_package::Platform, PathBuf)>,
    controller: Vec<(fmu_package::Platform, PathBuf)>,
}

fn fmu(root: &Path, targets: &[Target]) -> Result<(), String> {
    let target = target_dir(root);
    let out = target.join("fmu");
    let mut sets: Vec<(PathBuf, FmuSet)> = Vec::new();
    for &t in targets {
        let libs = cross::build(root, &target, t, &CDYLIBS).map_err(|e| e.to_string())?;
        let dir = t
            .fmu_subfolder()
            .map_or_else(|| out.clone(), |s| out.join(s));
        let i = match sets.iter().position(|(d, _)| *d == dir) {
            Some(i) => i,
            None => {
                sets.push((dir, FmuSet::default()));
                sets.len() - 1
            }
        };
        let set = &mut sets[i].1;
        set.plant.push((t.platform(), libs[0].clone()));
        set.controller.push((t.platform(), libs[1].clone()));
    }
    // A subfolder of a platform not built this time would keep FMUs of an older build.
    for stale in Target::ALL
        .iter()
        .filter(|t| !targets.contains(t))
        .filter_map(|t| t.fmu_subfolder())
        .map(|s| out.join(s))
        .filter(|d| d.exists())
    {
        std::fs::remove_dir_all(&stale)
            .map_err(|e| format!("cannot remove the stale {}: {e}", stale.display()))?;
        println!("removed {} (not built this time)", stale.display());
    }
    for (dir, set) in sets {
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let plant = package::plant(&set.plant, &dir)?;
        let controller = package::controller(&set.controller, &dir)?;
        // The motor loop as a standard SSP system: one nominal back-and-forth motion.
        let ssp = dir.join("ClmLoop.ssp");
        pgnn_study::ssp::write_clm_loop_ssp(&ssp, &plant, &controller, NOMINAL_CYCLE_DURATION)
            .map_err(|e| format!("cannot write {}: {e}", ssp.display()))?;
        for path in [plant, controller, ssp] {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// The platforms of `cargo xtask fmu [--platforms LIST]`.
fn platforms(args: &[String]) -> Result<Vec<Target>, String> {
    let list = match args {
        [] => return Target::host().map(|t| vec![t]).map_err(|e| e.to_string()),
        [flag, list] if flag == "--platforms" => list.as_str(),
        [flag] if flag.starts_with("--platforms=") => &flag["--platforms=".len()..],
        _ => return Err(USAGE.into()),
    };
    Target::parse_list(list).map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.split_first() {
        Some((task, rest)) if task == "fmu" => {
            platforms(rest).and_then(|targets| fmu(&workspace_root(), &targets))
        }
        _ => Err(USAGE.into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
