//! Packaging an FMU: `modelDescription.xml` (generated from the model's variable table),
//! `binaries/linux64/<modelIdentifier>.so`, `resources/`, `documentation/index.html`.

use std::io::Write;
use std::path::{Path, PathBuf};

use fmu_controller::PgnnController;
use fmu_export::Model;
use fmu_plant::ClmPlant;
use model_description::{ModelDescription, VariableType};
use zip::write::SimpleFileOptions;

struct Contents {
    model_description: String,
    binary: PathBuf,
    resources: Vec<(String, Vec<u8>)>,
}

fn write_fmu(
    out: &Path,
    identifier: &str,
    c: &Contents,
    md: &ModelDescription,
) -> Result<PathBuf, String> {
    let path = out.join(format!("{identifier}.fmu"));
    let file = std::fs::File::create(&path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let binary =
        std::fs::read(&c.binary).map_err(|e| format!("cannot read {}: {e}", c.binary.display()))?;
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            c.model_description.clone().into_bytes(),
        ),
        (format!("binaries/linux64/{identifier}.so"), binary),
        (
            "documentation/index.html".into(),
            documentation(md).into_bytes(),
        ),
    ];
    entries.extend(
        c.resources
            .iter()
            .map(|(name, bytes)| (format!("resources/{name}"), bytes.clone())),
    );
    if c.resources.is_empty() {
        // Keep an (empty) resources folder: importers pass its URI to fmi2Instantiate.
        zip.add_directory("resources/", opts)
            .map_err(|e| e.to_string())?;
    }
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| e.to_string())?;
        zip.write_all(&bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(path)
}

/// A short HTML page generated from the modelDescription: what the FMU is and its variables.
fn documentation(md: &ModelDescription) -> String {
    let mut rows = String::new();
    for v in &md.model_variables.variables {
        let (ty, unit, start) = match &v.kind {
            VariableType::Real(r) => (
                "Real",
                r.unit.clone().unwrap_or_default(),
                r.start.map(|s| s.to_string()).unwrap_or_default(),
            ),
            VariableType::Integer(i) => (
                "Integer",
                String::new(),
                i.start.map(|s| s.to_string()).unwrap_or_default(),
            ),
            VariableType::Boolean(b) => (
                "Boolean",
                String::new(),
                b.start.map(|s| s.to_string()).unwrap_or_default(),
            ),
            VariableType::String(s) => {
                ("String", String::new(), s.start.clone().unwrap_or_default())
            }
            _ => ("", String::new(), String::new()),
        };
        rows += &format!(
            "<tr><td>{}</td><td>{:?}</td><td>{ty}</td><td>{unit}</td><td>{}</td><td>{}</td></tr>\n",
            html(&v.name),
            v.causality,
            html(&start),
            html(v.description.as_deref().unwrap_or(""))
        );
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head><body>\n<h1>{name}</h1>\n<p>{desc}</p>\n\
         <p>FMI 2.0 co-simulation, communication step 1e-4 s (a whole number of samples for the controller).</p>\n\
         <table border=\"1\"><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n</body></html>\n",
        name = html(&md.model_name),
        desc = html(md.description.as_deref().unwrap_or("")),
    )
}

fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `ClmPlant.fmu`.
pub fn plant(release: &Path, out: &Path) -> Result<PathBuf, String> {
    let c = Contents {
        model_description: fmu_export::model_description_xml::<ClmPlant>(),
        binary: release.join("libfmu_plant.so"),
        resources: Vec::new(),
    };
    write_fmu(
        out,
        ClmPlant::INFO.model_identifier,
        &c,
        &fmu_export::model_description::<ClmPlant>(),
    )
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

/// `PgnnController.fmu`, with the default feedforward files in `resources/`.
pub fn controller(release: &Path, out: &Path) -> Result<PathBuf, String> {
    let c = Contents {
        model_description: fmu_export::model_description_xml::<PgnnController>(),
        binary: release.join("libfmu_controller.so"),
        resources: default_feedforwards(),
    };
    write_fmu(
        out,
        PgnnController::INFO.model_identifier,
        &c,
        &fmu_export::model_description::<PgnnController>(),
    )
}
