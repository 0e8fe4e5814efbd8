//! The controller's reference as the `trajectory` parameter chooses it: one of the paper's
//! presets, a custom back-and-forth motion, or the external input `r_next`.

use pgnn_physics::trajectory::Preset;
use serde::{Deserialize, Serialize};

fmu_export::enumeration! {
    /// The controller's reference, the `trajectory` parameter.
    #[derive(Default, Serialize, Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Trajectory: "Trajectory" = "Reference of the controller", what "trajectory" {
        #[default]
        Nominal = "nominal": "The paper's nominal back-and-forth motion",
        Fast = "fast": "The paper's fast motion",
        Slow = "slow": "The paper's slow motion",
        Custom = "custom": "Back-and-forth motion with the limits distance, max_velocity, max_acceleration, max_jerk",
        External = "external": "From the input r_next (one sample ahead); every communication step must be one sample",
    }
}

impl Trajectory {
    /// The paper's preset of this choice, if it is one.
    pub fn preset(self) -> Option<Preset> {
        match self {
            Trajectory::Nominal => Some(Preset::Nominal),
            Trajectory::Fast => Some(Preset::Fast),
            Trajectory::Slow => Some(Preset::Slow),
            Trajectory::Custom | Trajectory::External => None,
        }
    }
}
