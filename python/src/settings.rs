//! The settings the CLI's argument groups make (`master`'s `options.rs` and `train.rs`),
//! made the same way from Python's arguments: feedback, reference motion, network kind and
//! activation, and the default FMUs.

use std::path::{Path, PathBuf};

use pgnn_network::{Activation, Kind};
use pgnn_physics::feedback::FeedbackSettings;
use pgnn_physics::params::TS;
use pgnn_physics::trajectory::{MotionLimits, Preset};
use pgnn_plant_loop::Motion;

use crate::errors::Failure;

/// The feedback from the mass, or the gain, else the paper's; checked against the
/// controller's sample time (`pgnn --mass M | --fb-gain G [--fb-bandwidth B]`).
pub fn feedback(
    mass: Option<f64>,
    fb_gain: Option<f64>,
    fb_bandwidth: Option<f64>,
) -> Result<FeedbackSettings, Failure> {
    if mass.is_some() && fb_gain.is_some() {
        return Err(Failure::setting(
            "mass and fb_gain both set the feedback gain: give one of them",
        ));
    }
    let bandwidth = fb_bandwidth.unwrap_or(FeedbackSettings::PAPER.bandwidth);
    let settings = match (mass, fb_gain) {
        (Some(m), _) => FeedbackSettings::for_mass(m, bandwidth)?,
        (None, gain) => FeedbackSettings {
            gain: gain.unwrap_or(FeedbackSettings::PAPER.gain),
            bandwidth,
        },
    };
    settings.validate(TS)?;
    Ok(settings)
}

/// The limits of a custom motion; each `None` is the nominal reference's.
#[derive(Debug, Clone, Copy, Default)]
pub struct Limits {
    pub distance: Option<f64>,
    pub max_velocity: Option<f64>,
    pub max_acceleration: Option<f64>,
    pub max_jerk: Option<f64>,
}

impl Limits {
    /// The motion named `name`: a preset, or `custom` with these limits (checked).
    pub fn motion(&self, name: &str) -> Result<Motion, Failure> {
        if name == "custom" {
            let nominal = Preset::Nominal.limits();
            let limits = MotionLimits {
                distance: self.distance.unwrap_or(nominal.distance),
                velocity: self.max_velocity.unwrap_or(nominal.velocity),
                acceleration: self.max_acceleration.unwrap_or(nominal.acceleration),
                jerk: self.max_jerk.unwrap_or(nominal.jerk),
            };
            limits.validate()?;
            return Ok(Motion::Custom(limits));
        }
        Preset::from_name(name).map(Motion::Preset).ok_or_else(|| {
            Failure::setting(format!(
                "unknown trajectory `{name}`; expected nominal, fast, slow or custom"
            ))
        })
    }
}

/// The network kind named `name` (the one place a kind's name is parsed).
pub fn network_kind(name: &str) -> Result<Kind, Failure> {
    Kind::from_name(name).ok_or_else(|| {
        Failure::setting(format!(
            "unknown kind `{name}`; expected nnarx, pgnn1 or pgnn2"
        ))
    })
}

/// The hidden activation named `name`.
pub fn activation(name: &str) -> Result<Activation, Failure> {
    Activation::from_name(name).ok_or_else(|| {
        Failure::setting(format!(
            "unknown activation `{name}`; expected relu or tanh"
        ))
    })
}

/// The folder `cargo xtask fmu` writes to, in the checkout this package was built from.
fn checkout_fmus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("target")
        .join("fmu")
}

/// The folder with `ClmPlant.fmu` and `PgnnController.fmu`: `dir` if given, else
/// `$PGNN_FMU_DIR`, else `target/fmu` (the CLI's default, from the working folder) if it
/// holds the controller, else `target/fmu` of the checkout the package was built from.
pub fn fmu_dir(dir: Option<PathBuf>) -> PathBuf {
    if let Some(d) = dir {
        return d;
    }
    if let Some(d) = std::env::var_os("PGNN_FMU_DIR") {
        return PathBuf::from(d);
    }
    let local = PathBuf::from("target/fmu");
    if local.join("PgnnController.fmu").is_file() {
        return local;
    }
    let checkout = checkout_fmus();
    if checkout.join("PgnnController.fmu").is_file() {
        checkout
    } else {
        local
    }
}

/// The controller FMU: `path` if given, else `PgnnController.fmu` of [`fmu_dir`].
pub fn controller(path: Option<PathBuf>) -> PathBuf {
    path.unwrap_or_else(|| fmu_dir(None).join("PgnnController.fmu"))
}

/// Refuses a missing FMU with what to do about it (the CLI's `require_file`).
pub fn require_file(path: &Path, what: &str) -> Result<(), Failure> {
    if path.is_file() {
        return Ok(());
    }
    Err(Failure::input(format!(
        "{} not found ({what}){}",
        path.display(),
        if path.ends_with("PgnnController.fmu") {
            ": build it with `cargo xtask fmu`, or pass controller="
        } else {
            ""
        }
    )))
}
