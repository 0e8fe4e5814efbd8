//! The project's two FMUs as parts for `fmu-package`: the modelDescription generated from
//! each model's variable table, the release cdylib, the resources and the documentation.

use std::path::{Path, PathBuf};

use fmu_controller::PgnnController;
use fmu_export::Model;
use fmu_package::{FmuContents, Platform, documentation, write_fmu};
use fmu_plant::ClmPlant;

/// The platform `cargo build --release` builds for here.
pub const PLATFORM: Platform = Platform::Linux64;

/// What the documentation page says about stepping both FMUs.
const STEPPING: &str = "FMI 2.0 co-simulation, communication step 1e-4 s (a whole number of samples for the controller).";

/// The parts of the FMU of model `M`: its generated description, the cdylib `lib_name`
/// from `release`, and `resources`.
fn contents<M: Model>(
    release: &Path,
    lib_name: &str,
    resources: Vec<(String, Vec<u8>)>,
) -> Result<FmuContents, String> {
    let binary = release.join(PLATFORM.cdylib_file_name(lib_name));
    let bytes =
        std::fs::read(&binary).map_err(|e| format!("cannot read {}: {e}", binary.display()))?;
    let md = fmu_export::model_description::<M>();
    Ok(FmuContents {
        documentation: Some(documentation(&md, STEPPING)),
        model_description: md,
        binaries: vec![(PLATFORM, bytes)],
        resources,
    })
}

/// Writes `<modelIdentifier>.fmu` of `contents` to `out`.
fn write(out: &Path, identifier: &str, contents: &FmuContents) -> Result<PathBuf, String> {
    let path = out.join(format!("{identifier}.fmu"));
    write_fmu(&path, contents).map_err(|e| e.to_string())?;
    Ok(path)
}

/// The parts of `ClmPlant.fmu`.
pub fn plant_contents(release: &Path) -> Result<FmuContents, String> {
    contents::<ClmPlant>(release, "fmu_plant", Vec::new())
}

/// The default feedforward files: the baselines identified on the default plant, and the
/// friction compensator as the model the FMU ships (`feedforward = "default"`).
fn default_feedforwards() -> Vec<(String, Vec<u8>)> {
    let models = pgnn_models::default_baselines();
    let mut files: Vec<(String, Vec<u8>)> = models
        .iter()
        .map(|m| (format!("{}.json", m.kind()), m.to_json().into_bytes()))
        .collect();
    if let Some(friction) = models.iter().find(|m| m.kind() == "friction") {
        files.push((
            pgnn_models::DEFAULT_FILE.into(),
            friction.to_json().into_bytes(),
        ));
    }
    files
}

/// The parts of `PgnnController.fmu`, with the default feedforward files in `resources/`.
pub fn controller_contents(release: &Path) -> Result<FmuContents, String> {
    contents::<PgnnController>(release, "fmu_controller", default_feedforwards())
}

/// `ClmPlant.fmu`.
pub fn plant(release: &Path, out: &Path) -> Result<PathBuf, String> {
    write(
        out,
        ClmPlant::INFO.model_identifier,
        &plant_contents(release)?,
    )
}

/// `PgnnController.fmu`.
pub fn controller(release: &Path, out: &Path) -> Result<PathBuf, String> {
    write(
        out,
        PgnnController::INFO.model_identifier,
        &controller_contents(release)?,
    )
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::*;

    /// A release folder with stand-ins for the two cdylibs.
    fn release() -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        for lib in ["fmu_plant", "fmu_controller"] {
            let name = PLATFORM.cdylib_file_name(lib);
            std::fs::write(dir.path().join(name), format!("{lib} library")).unwrap();
        }
        dir
    }

    fn entry(fmu: &Path, name: &str) -> Vec<u8> {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
        let mut bytes = Vec::new();
        zip.by_name(name).unwrap().read_to_end(&mut bytes).unwrap();
        bytes
    }

    #[test]
    fn the_controller_fmu_carries_its_generated_description_binary_and_feedforwards() {
        let release = release();
        let out = tempfile::tempdir().unwrap();
        let fmu = controller(release.path(), out.path()).unwrap();
        assert!(fmu.ends_with("PgnnController.fmu"));
        // The description the FMU checks its GUID against at fmi2Instantiate.
        assert_eq!(
            entry(&fmu, "modelDescription.xml"),
            fmu_export::model_description_xml::<PgnnController>().into_bytes()
        );
        assert_eq!(
            entry(&fmu, "binaries/linux64/PgnnController.so"),
            b"fmu_controller library"
        );
        let page = String::from_utf8(entry(&fmu, "documentation/index.html")).unwrap();
        assert!(
            page.contains(STEPPING)
                && page.contains("<tr><td>u_ff</td><td>Output</td><td>Real</td><td>N</td>"),
            "{page}"
        );
        let contents = fmu_package::read_fmu(&fmu).unwrap();
        let names: Vec<&str> = contents.resources.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "mass.json",
                "friction.json",
                "ideal.json",
                "feedforward.json"
            ]
        );
        assert_eq!(
            contents.resource("feedforward.json"),
            contents.resource("friction.json")
        );
        assert_eq!(contents, controller_contents(release.path()).unwrap());
    }

    #[test]
    fn the_plant_fmu_has_an_empty_resources_folder() {
        let release = release();
        let out = tempfile::tempdir().unwrap();
        let fmu = plant(release.path(), out.path()).unwrap();
        let zip = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
        let names: Vec<&str> = (0..zip.len())
            .map(|i| zip.name_for_index(i).unwrap())
            .collect();
        assert_eq!(
            names,
            [
                "resources/",
                "modelDescription.xml",
                "binaries/linux64/ClmPlant.so",
                "documentation/index.html"
            ]
        );
    }

    #[test]
    fn a_missing_cdylib_is_named() {
        let empty = tempfile::tempdir().unwrap();
        let err = plant(empty.path(), empty.path()).unwrap_err();
        assert!(err.contains("libfmu_plant.so"), "{err}");
    }
}
