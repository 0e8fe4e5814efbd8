//! What a study run is given: where it writes, what it simulates, and its settings.

use std::path::{Path, PathBuf};

use pgnn_physics::feedback::FeedbackSettings;
use pgnn_physics::identification::ExperimentConfig;
use pgnn_physics::params::PlantParams;

use crate::extrapolation::Extrapolation;
use crate::models::{
    NetworkConfig, certified_configs, extended_configs, extrapolation_configs, paper_configs,
};
use pgnn_plant_loop::topology::LoopTopology;

/// How, and on which plant, the study simulates its loops.
#[derive(Debug, Clone, PartialEq)]
pub enum Simulation {
    /// The in-process closed loop of `pgnn-physics` on this plant (no FMI).
    InProcess(PlantParams),
    /// A plant FMU and the controller FMU, connected as `topology` says and co-simulated
    /// by the pgnn master; each model goes into its own copy of `controller`.
    CoSimulation {
        /// The plant FMU.
        plant: PathBuf,
        /// `PgnnController.fmu` from `cargo xtask fmu`.
        controller: PathBuf,
        /// The plant's loop variables.
        topology: LoopTopology,
    },
}

impl Simulation {
    /// `ClmPlant.fmu` and `PgnnController.fmu` in `fmu_dir` (what `cargo xtask fmu`
    /// writes to `target/fmu`), in the loop of [`LoopTopology::clm`].
    pub fn clm_fmus(fmu_dir: &Path) -> Self {
        Simulation::CoSimulation {
            plant: fmu_dir.join("ClmPlant.fmu"),
            controller: fmu_dir.join("PgnnController.fmu"),
            topology: LoopTopology::clm(),
        }
    }
}

/// The settings of one study run.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyConfig {
    /// Output folder: `report.md`, `results.json`, `identification.csv`, `models/`,
    /// `fmus/` (co-simulation only) and the figures.
    pub out: PathBuf,
    /// The plant and how it is simulated.
    pub simulation: Simulation,
    /// The identification experiment, its dither seed included.
    pub experiment: ExperimentConfig,
    /// The network configurations to train, in table order.
    pub configs: Vec<NetworkConfig>,
    /// Restarts per configuration (the paper: 50).
    pub restarts: usize,
    /// Seed of the networks' initial weights.
    pub train_seed: u64,
    /// The plant's true parameters when they are known: adds the ideal feedforward (true
    /// mass and friction, beyond the paper) to the tracking comparison.
    pub ideal: Option<PlantParams>,
    /// Whether this is the quick run (the report says so).
    pub quick: bool,
    /// Whether the plant is the paper's motor (`ClmPlant`): the report then compares with
    /// the paper's numbers and lists the deviations from its set-up.
    pub paper_plant: bool,
    /// Whether this is the extended study: the regularized and orthogonal
    /// PGNN-II configurations beside the paper's twelve, and the report's drift and
    /// certificate tables.
    pub extended: bool,
    /// The x rows (docs/extrapolation.md): identified over this envelope, trained with
    /// physics compliance on its grid, beside the others; `None` without them.
    pub extrapolation: Option<Extrapolation>,
}

impl StudyConfig {
    /// The paper's restarts per configuration.
    pub const PAPER_RESTARTS: usize = 50;
    /// Restarts of the quick run.
    pub const QUICK_RESTARTS: usize = 5;

    /// The paper's study of the motor of Table I, written to `out`: identification with
    /// dither seed 0, the twelve configurations with 50 restarts from seed 1, the ideal
    /// feedforward of the default plant beside them.
    pub fn paper(out: &Path, simulation: Simulation) -> Self {
        Self {
            out: out.to_owned(),
            simulation,
            experiment: ExperimentConfig::paper(0),
            configs: paper_configs(),
            restarts: Self::PAPER_RESTARTS,
            train_seed: 1,
            ideal: Some(PlantParams::default()),
            quick: false,
            paper_plant: true,
            extended: false,
            extrapolation: None,
        }
    }

    /// The same study extended with the regularized and orthogonal-projection
    /// PGNN-II configurations after the paper's.
    pub fn extended(mut self) -> Self {
        self.extended = true;
        self.adding(extended_configs())
    }

    /// The same study with PGNN-I and PGNN-II also trained with the stability certificate
    /// imposed (`pgnn1c-*`, `pgnn2c-*`, after the other configurations): what the
    /// certificate costs in tracking, configuration by configuration.
    pub fn certified(self) -> Self {
        self.adding(certified_configs())
    }

    /// The same study with the x rows (`pgnn1x-*`, `pgnn2x-*`, and the baselines `mass-x`,
    /// `friction-x`) identified and trained as `x` says, after the other configurations.
    pub fn with_extrapolation(mut self, x: Extrapolation) -> Self {
        self.extrapolation = Some(x);
        self.adding(extrapolation_configs())
    }

    /// The same with those of `configs` it lacks after its own, in their order.
    fn adding(mut self, configs: Vec<NetworkConfig>) -> Self {
        for c in configs {
            if !self.configs.contains(&c) {
                self.configs.push(c);
            }
        }
        self
    }

    /// The paper's study on someone else's plant (`simulation`), written to `out`: the
    /// paper's experiment, configurations, restarts and seeds with the feedback
    /// `feedback`; no ideal feedforward, since the plant's true parameters are unknown.
    pub fn plant(out: &Path, simulation: Simulation, feedback: FeedbackSettings) -> Self {
        Self {
            experiment: ExperimentConfig {
                feedback,
                ..ExperimentConfig::paper(0)
            },
            ideal: None,
            paper_plant: false,
            ..Self::paper(out, simulation)
        }
    }
}
