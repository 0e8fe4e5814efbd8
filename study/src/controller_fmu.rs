//! A controller FMU per model: the packaged `PgnnController.fmu` rebuilt from its parts
//! with the model as the feedforward it ships (`resources/feedforward.json`, what
//! `feedforward = "default"` runs). The archive layout is `fmu-package`'s.

use std::path::Path;

use fmu_package::{FmuContents, read_fmu, write_fmu};
use pgnn_models::FeedforwardModel;

use crate::error::StudyError;

/// The parts of the controller FMU `template` (from `cargo xtask fmu`).
pub fn read_template(template: &Path) -> Result<FmuContents, StudyError> {
    let contents = read_fmu(template)?;
    if contents.resource(pgnn_models::DEFAULT_FILE).is_none() {
        return Err(StudyError::Setting(format!(
            "{}: no resources/{}: not a PgnnController FMU",
            template.display(),
            pgnn_models::DEFAULT_FILE
        )));
    }
    Ok(contents)
}

/// Writes the controller FMU `out`: `template` with `model` as its shipped feedforward.
pub fn write_controller_fmu(
    template: &FmuContents,
    model: &FeedforwardModel,
    out: &Path,
) -> Result<(), StudyError> {
    let mut contents = template.clone();
    contents.set_resource(pgnn_models::DEFAULT_FILE, model.to_json().into_bytes());
    write_fmu(out, &contents)?;
    Ok(())
}
