//! The feedforward models a controller runs, and their model file.
//!
//! A model file is JSON with a `kind` tag and the model's parameters, e.g.
//! `{"kind": "friction", "m": 19.97, "fv": 39.4, "fc": 8.89, "ts": 0.0001}`. The
//! controller FMU reads `resources/<kind>.json` of its FMU by default, or the file its
//! `model_file` parameter names; `pgnn` commands read and write the same files.
//! Numbers are written so that they read back bit for bit (`float_roundtrip`).

use std::path::{Path, PathBuf};

use pgnn_network::{Kind, Network};
use pgnn_physics::feedforward::{
    FrictionCompensator, IdealFeedforward, InverseModel, MassFeedforward, Window,
};
use serde::{Deserialize, Serialize};

mod certificate;
mod learned;
pub mod shipped;

pub use certificate::Certificate;
pub use learned::{
    ComplianceRecord, LearnedModel, MAX_HIDDEN, PrefilterRecord, RegularizationRecord,
    TrainingRecord,
};

/// The largest model file read (bytes): a learned model of [`MAX_HIDDEN`] neurons is
/// below 1 MiB of JSON.
pub const MAX_MODEL_FILE_BYTES: u64 = 16 << 20;

/// Why a model file was refused.
#[derive(Debug, thiserror::Error)]
pub enum ModelFileError {
    /// The default file was asked for, but no resources folder is known.
    #[error(
        "no resources folder is known (fmuResourceLocation), so the default model file cannot be found; set `model_file`"
    )]
    NoResources,
    /// No `model_file` was given and the FMU's resources hold no model of that kind: the
    /// default controller FMU ships mass, friction and ideal (and the default), not the
    /// learned kinds, which need a file made by `pgnn train`.
    #[error(
        "feedforward `{kind}` needs a model file: this FMU does not ship one ({path} does not exist); \
         set `model_file` to a model made by `pgnn train --kind {kind}`, or use a controller FMU made \
         by `pgnn export` that ships it"
    )]
    NotShipped {
        /// The kind asked for.
        kind: FeedforwardKind,
        /// Where the shipped model would be.
        path: PathBuf,
    },
    /// Reading failed, or the file is no regular file, or is too large (FIFOs, devices
    /// and files over [`MAX_MODEL_FILE_BYTES`] are refused before they are read).
    #[error("cannot read the feedforward model file {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        source: untrusted_input::Error,
    },
    /// Not valid JSON of a model.
    #[error("malformed feedforward model file {path}: {source}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The parse error.
        source: serde_json::Error,
    },
    /// The file holds another kind than asked for.
    #[error("the model file {path} holds a `{found}` feedforward, but `{wanted}` was asked for")]
    KindMismatch {
        /// The file.
        path: PathBuf,
        /// Its kind.
        found: FeedforwardKind,
        /// The kind asked for.
        wanted: FeedforwardKind,
    },
    /// A learned model that does not hold together (sizes, normalization, kind).
    #[error("invalid learned model in {path}: {reason}")]
    InvalidNetwork {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The file was made for another sample time.
    #[error(
        "the model file {path} was made for ts = {file_ts} s, the controller runs at ts = {ts} s"
    )]
    SampleTime {
        /// The file.
        path: PathBuf,
        /// Its sample time.
        file_ts: f64,
        /// The controller's.
        ts: f64,
    },
}

model_description::enumeration! {
    /// The kinds of feedforward, by the names used in model files, in the controller FMU's
    /// `feedforward` parameter (an Enumeration of these items in this order, values 1 to
    /// 8) and on the command line. [`FeedforwardKind::Default`] means "whatever model the
    /// FMU ships": `resources/feedforward.json` (or `model_file`) of any kind, so a
    /// controller FMU made for one model is a drop-in.
    #[derive(Default, Serialize, Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum FeedforwardKind: "Feedforward" = "Feedforward of the controller; the learned kinds (nnarx, pgnn1, pgnn2) need model_file unless the FMU ships resources/<kind>.json", what "feedforward kind" {
        #[default]
        Default = "default": "The model this FMU ships (resources/feedforward.json; the friction compensator in the default FMU, the exported model in one made by pgnn export)",
        None = "none": "No feedforward",
        Mass = "mass": "Mass-acceleration feedforward, eq. (8) (resources/mass.json or model_file)",
        Friction = "friction": "Friction compensator: mass, viscous and Coulomb friction (resources/friction.json or model_file)",
        Ideal = "ideal": "Inverse of the true plant without ripple (resources/ideal.json or model_file)",
        Nnarx = "nnarx": "Learned NNARX network, eq. (9): needs model_file (made by pgnn train --kind nnarx)",
        Pgnn1 = "pgnn1": "Learned PGNN-I, eq. (10): needs model_file (made by pgnn train --kind pgnn1)",
        Pgnn2 = "pgnn2": "Learned PGNN-II, eq. (11): needs model_file (made by pgnn train --kind pgnn2)",
    }
}

/// The file name of the shipped model in an FMU's `resources/`.
pub const DEFAULT_FILE: &str = "feedforward.json";

/// Every feedforward a controller can run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum FeedforwardModel {
    /// No feedforward.
    None,
    /// Mass-acceleration, eq. (8).
    Mass(MassFeedforward),
    /// Friction compensator, eq. (9).
    Friction(FrictionCompensator),
    /// The true plant's mass and friction (ripple excluded).
    Ideal(IdealFeedforward),
    /// Black-box NNARX, eq. (10).
    Nnarx(LearnedModel),
    /// PGNN-I, eq. (15).
    Pgnn1(LearnedModel),
    /// PGNN-II, eq. (16).
    Pgnn2(LearnedModel),
}

impl FeedforwardModel {
    /// The model's kind (never [`FeedforwardKind::Default`]); its name is the file's
    /// `kind` tag.
    pub fn kind(&self) -> FeedforwardKind {
        match self {
            Self::None => FeedforwardKind::None,
            Self::Mass(_) => FeedforwardKind::Mass,
            Self::Friction(_) => FeedforwardKind::Friction,
            Self::Ideal(_) => FeedforwardKind::Ideal,
            Self::Nnarx(_) => FeedforwardKind::Nnarx,
            Self::Pgnn1(_) => FeedforwardKind::Pgnn1,
            Self::Pgnn2(_) => FeedforwardKind::Pgnn2,
        }
    }

    /// A learned model as the variant of its network's kind.
    pub fn learned(model: LearnedModel) -> Self {
        match model.network.kind {
            Kind::Nnarx => Self::Nnarx(model),
            Kind::Pgnn1 => Self::Pgnn1(model),
            Kind::Pgnn2 => Self::Pgnn2(model),
        }
    }

    /// The learned model, to amend its training record (`None` for the baselines).
    pub fn learned_mut(&mut self) -> Option<&mut LearnedModel> {
        match self {
            Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) => Some(m),
            _ => None,
        }
    }

    /// The network of a learned model.
    pub fn network(&self) -> Option<&Network> {
        match self {
            Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) => Some(&m.network),
            _ => None,
        }
    }

    /// The sample time the model was made for (`None` for no feedforward).
    pub fn ts(&self) -> Option<f64> {
        match self {
            Self::None => None,
            Self::Mass(m) => Some(m.ts),
            Self::Friction(f) => Some(f.ts),
            Self::Ideal(i) => Some(i.ts),
            Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) => Some(m.network.ts),
        }
    }

    /// The model in words, for the description and documentation of a controller FMU that
    /// ships it: the kind, and the network's size, activation and training data (SHA-256)
    /// for a learned model, or the parameters of a baseline.
    pub fn describe(&self) -> String {
        match self {
            Self::None => "no feedforward".into(),
            Self::Mass(m) => format!("mass-acceleration feedforward (m = {} kg)", m.m),
            Self::Friction(f) => format!(
                "friction compensator (m = {} kg, fv = {} N/(m/s), fc = {} N)",
                f.m, f.fv, f.fc
            ),
            Self::Ideal(i) => format!(
                "ideal feedforward (true mass {} kg and friction)",
                i.plant.mass
            ),
            Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) => format!(
                "{} (kind {}), {} hidden neurons, {} activation, trained on data with SHA-256 {}",
                match m.network.kind {
                    Kind::Nnarx => "NNARX",
                    Kind::Pgnn1 => "PGNN-I",
                    Kind::Pgnn2 => "PGNN-II",
                },
                self.kind(),
                m.network.hidden,
                m.network.activation.name(),
                m.training.data_hash
            ),
        }
    }

    /// The model as a model file's text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("models serialize")
    }

    /// Reads a model file and checks that a learned model holds together.
    pub fn read(path: &Path) -> Result<Self, ModelFileError> {
        let text = untrusted_input::read_text(path, MAX_MODEL_FILE_BYTES).map_err(|source| {
            ModelFileError::Read {
                path: path.into(),
                source,
            }
        })?;
        Self::from_json(&text, path)
    }

    /// Parses a model file's text and checks that a learned model holds together
    /// (`path` names the file in errors).
    pub fn from_json(text: &str, path: &Path) -> Result<Self, ModelFileError> {
        let model: Self =
            serde_json::from_str(text).map_err(|source| ModelFileError::Malformed {
                path: path.into(),
                source,
            })?;
        if let Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) = &model {
            m.check(model.kind().name())
                .map_err(|reason| ModelFileError::InvalidNetwork {
                    path: path.into(),
                    reason,
                })?;
        }
        Ok(model)
    }

    /// Whether this model (e.g. one restored from an FMU state, not read from a file) is
    /// one [`load`] could have given for `kind` at sample time `ts`: a learned model that
    /// holds together, of the kind asked for, made for `ts`.
    pub fn check_fits(&self, kind: FeedforwardKind, ts: f64) -> Result<(), String> {
        if let Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) = self {
            m.check(self.kind().name())?;
        }
        if kind != FeedforwardKind::Default && self.kind() != kind {
            return Err(format!(
                "a `{}` feedforward, but `{kind}` was asked for",
                self.kind()
            ));
        }
        match self.ts() {
            Some(file_ts) if !fits_sample_time(file_ts, ts) => Err(format!(
                "a feedforward made for ts = {file_ts} s, the controller runs at ts = {ts} s"
            )),
            _ => Ok(()),
        }
    }

    /// Writes the model file; refused (`InvalidData`, naming the field) if the file would
    /// not read back: JSON has no NaN or infinity, so a non-finite number (a training
    /// whose losses overflowed) would be written as `null`, which [`Self::read`] refuses.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let value = serde_json::to_value(self).expect("models serialize");
        if let Some(field) = first_null(&value, String::new()) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("{field} is not a finite number: the model file would not load"),
            ));
        }
        std::fs::write(path, self.to_json())
    }
}

/// The path (`training.test_mse`, `network.params[3]`) of the first `null` in `value`.
fn first_null(value: &serde_json::Value, at: String) -> Option<String> {
    use serde_json::Value;
    match value {
        Value::Null => Some(at),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| first_null(v, format!("{at}[{i}]"))),
        Value::Object(fields) => fields.iter().find_map(|(k, v)| {
            let path = if at.is_empty() {
                k.clone()
            } else {
                format!("{at}.{k}")
            };
            first_null(v, path)
        }),
        _ => None,
    }
}

impl InverseModel for FeedforwardModel {
    #[inline]
    fn force(&self, w: &Window, u_prev: f64) -> f64 {
        match self {
            Self::None => 0.0,
            Self::Mass(m) => m.force(w, u_prev),
            Self::Friction(f) => f.force(w, u_prev),
            Self::Ideal(i) => i.force(w, u_prev),
            Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) => m.network.force(w, u_prev),
        }
    }
}

/// The dither seed of the identification behind the default baseline models.
pub const DEFAULT_IDENTIFICATION_SEED: u64 = 0;

/// The baselines identified on the default plant from the paper's experiment with
/// [`DEFAULT_IDENTIFICATION_SEED`], plus the ideal one: the files packaged into the
/// controller FMU's `resources/` and the default of `pgnn loop`.
pub fn default_baselines() -> Vec<FeedforwardModel> {
    use pgnn_physics::identification::{
        ExperimentConfig, Split, fit_friction, fit_mass, run_experiment,
    };
    use pgnn_physics::params::{PlantParams, TS};
    let plant = PlantParams::default();
    let data = run_experiment(
        &plant,
        &ExperimentConfig::paper(DEFAULT_IDENTIFICATION_SEED),
    )
    .expect("the default experiment is valid");
    let train = Split::paper(data.usable()).train;
    vec![
        FeedforwardModel::Mass(fit_mass(&data, train.clone())),
        FeedforwardModel::Friction(fit_friction(&data, train)),
        FeedforwardModel::Ideal(IdealFeedforward { plant, ts: TS }),
    ]
}

/// Where the model of `kind` is read from: `model_file` if given (a relative path is
/// looked up in `resources` first, then taken as is), else `resources/<kind>.json`
/// (`resources/feedforward.json` for [`FeedforwardKind::Default`]).
pub fn model_path(
    kind: FeedforwardKind,
    model_file: &str,
    resources: Option<&Path>,
) -> Result<PathBuf, ModelFileError> {
    if model_file.is_empty() {
        let name = if kind == FeedforwardKind::Default {
            DEFAULT_FILE.to_owned()
        } else {
            format!("{kind}.json")
        };
        return Ok(resources.ok_or(ModelFileError::NoResources)?.join(name));
    }
    let given = PathBuf::from(model_file);
    if given.is_relative() {
        if let Some(in_resources) = resources.map(|dir| dir.join(&given)).filter(|p| p.exists()) {
            return Ok(in_resources);
        }
    }
    Ok(given)
}

/// Loads the feedforward of `kind` and checks it fits a controller at sample time `ts`.
pub fn load(
    kind: FeedforwardKind,
    model_file: &str,
    resources: Option<&Path>,
    ts: f64,
) -> Result<FeedforwardModel, ModelFileError> {
    if kind == FeedforwardKind::None {
        return Ok(FeedforwardModel::None);
    }
    let path = model_path(kind, model_file, resources)?;
    if model_file.is_empty() && !path.exists() {
        return Err(ModelFileError::NotShipped { kind, path });
    }
    let model = FeedforwardModel::read(&path)?;
    if kind != FeedforwardKind::Default && model.kind() != kind {
        return Err(ModelFileError::KindMismatch {
            path,
            found: model.kind(),
            wanted: kind,
        });
    }
    if let Some(file_ts) = model.ts() {
        if !fits_sample_time(file_ts, ts) {
            return Err(ModelFileError::SampleTime { path, file_ts, ts });
        }
    }
    Ok(model)
}

/// Whether a model made for `file_ts` runs at `ts` (equal up to rounding).
fn fits_sample_time(file_ts: f64, ts: f64) -> bool {
    (file_ts - ts).abs() <= 1e-12 * ts
}

#[cfg(test)]
mod tests {
    use super::*;
    use pgnn_physics::params::{PlantParams, TS};

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn files_round_trip_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let models = [
            FeedforwardModel::Mass(MassFeedforward {
                m: 19.962_663_617_903_058,
                ts: TS,
            }),
            FeedforwardModel::Friction(FrictionCompensator {
                m: 19.968,
                fv: 39.381_1,
                fc: 8.894_0 + 1e-15,
                ts: TS,
            }),
            FeedforwardModel::Ideal(IdealFeedforward {
                plant: PlantParams::default(),
                ts: TS,
            }),
        ];
        for m in models {
            let p = write(dir.path(), &format!("{}.json", m.kind()), &m.to_json());
            assert_eq!(FeedforwardModel::read(&p).unwrap(), m);
            assert_eq!(load(m.kind(), "", Some(dir.path()), TS).unwrap(), m);
        }
    }

    #[test]
    fn bad_files_are_refused_with_the_reason() {
        let dir = tempfile::tempdir().unwrap();
        let d = Some(dir.path());
        let err = |r: Result<FeedforwardModel, ModelFileError>| r.unwrap_err().to_string();
        let unknown = "pgnn9".parse::<FeedforwardKind>().unwrap_err().to_string();
        assert_eq!(
            unknown,
            "unknown feedforward kind `pgnn9`; expected one of default, none, mass, friction, ideal, nnarx, pgnn1, pgnn2"
        );
        use FeedforwardKind::{Friction, Mass};
        // No file of that kind in the resources: the FMU does not ship it.
        assert!(err(load(Mass, "", d, TS)).contains("needs a model file"));
        // A named file that is not there.
        assert!(err(load(Mass, "absent.json", d, TS)).contains("cannot read"));
        assert!(err(load(Mass, "", None, TS)).contains("no resources folder"));
        write(dir.path(), "mass.json", "{\"kind\": \"mass\", \"m\": ");
        assert!(err(load(Mass, "", d, TS)).contains("malformed"));
        write(dir.path(), "mass.json", "{\"kind\": \"mass\", \"m\": 20.0}");
        assert!(
            err(load(Mass, "", d, TS)).contains("malformed"),
            "missing ts"
        );
        write(
            dir.path(),
            "other.json",
            &FeedforwardModel::Mass(MassFeedforward { m: 20.0, ts: TS }).to_json(),
        );
        assert!(err(load(Friction, "other.json", d, TS)).contains("holds a `mass` feedforward"));
        assert!(err(load(Mass, "other.json", d, 2e-4)).contains("ts = 0.0001 s"));
        assert_eq!(
            load(FeedforwardKind::None, "", None, TS).unwrap(),
            FeedforwardModel::None
        );
    }

    #[test]
    fn the_kinds_keep_their_names_and_values() {
        use model_description::enumeration::Enumeration;
        let names: Vec<&str> = FeedforwardKind::ALL.iter().map(|k| k.name()).collect();
        assert_eq!(
            names,
            [
                "default", "none", "mass", "friction", "ideal", "nnarx", "pgnn1", "pgnn2"
            ]
        );
        for (value, kind) in (1..).zip(FeedforwardKind::ALL) {
            assert_eq!(kind.value(), value);
            assert_eq!(FeedforwardKind::from_value(value), Some(*kind));
            assert_eq!(kind.name().parse::<FeedforwardKind>(), Ok(*kind));
            let json = serde_json::to_string(kind).unwrap();
            assert_eq!(json, format!("\"{kind}\""));
            assert_eq!(
                serde_json::from_str::<FeedforwardKind>(&json).unwrap(),
                *kind
            );
        }
        assert_eq!(FeedforwardKind::from_value(9), None);
        assert_eq!(FeedforwardKind::TYPE.items.len(), 8);
        assert_eq!(FeedforwardKind::default(), FeedforwardKind::Default);
    }

    #[test]
    fn the_default_kind_takes_whatever_model_the_fmu_ships() {
        let dir = tempfile::tempdir().unwrap();
        let m = FeedforwardModel::Mass(MassFeedforward { m: 20.5, ts: TS });
        write(dir.path(), DEFAULT_FILE, &m.to_json());
        assert_eq!(
            load(FeedforwardKind::Default, "", Some(dir.path()), TS).unwrap(),
            m
        );
        write(dir.path(), "other.json", &FeedforwardModel::None.to_json());
        assert_eq!(
            load(FeedforwardKind::Default, "other.json", Some(dir.path()), TS).unwrap(),
            FeedforwardModel::None
        );
    }
}
