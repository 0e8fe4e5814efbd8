//! The `ClmPlant` model: parameters until initialization, then a `pgnn_physics::Plant`.

use fmu_export::{
    DefaultExperimentDef, InstantiateContext, Logger, Model, ModelInfo, StepError, UnitDef,
};
use pgnn_physics::params::{FrictionParams, PlantParams, Ripple, RippleHarmonic};
use pgnn_physics::plant::{IntegrationMode, IntegratorConfig, Plant, PlantState};
use serde::{Deserialize, Serialize};

/// The most samples of `ts` one communication step may integrate: 1e8 (10^4 s of
/// simulated time at the default ts = 1e-4 s, seconds of computing). A longer step is
/// refused instead of keeping the importer waiting for minutes or hours (a step of 1e6 s
/// would be 1e10 samples).
pub const MAX_SAMPLES_PER_STEP: u64 = 100_000_000;

/// Every parameter of the table, as set before initialization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub(crate) struct Parameters {
    pub(crate) m: f64,
    pub(crate) fc: f64,
    pub(crate) fv: f64,
    pub(crate) fs: f64,
    pub(crate) vs: f64,
    pub(crate) c1: f64,
    pub(crate) omega: f64,
    pub(crate) ripple_period: f64,
    pub(crate) ripple_a1: f64,
    pub(crate) ripple_phi1: f64,
    pub(crate) ripple_a2: f64,
    pub(crate) ripple_phi2: f64,
    pub(crate) y0: f64,
    pub(crate) v0: f64,
    pub(crate) ts: f64,
    pub(crate) substeps: i32,
}

impl Parameters {
    fn plant_params(&self) -> PlantParams {
        let harmonics = [
            (1, self.ripple_a1, self.ripple_phi1),
            (2, self.ripple_a2, self.ripple_phi2),
        ]
        .into_iter()
        .filter(|&(_, a, _)| a != 0.0)
        .map(|(harmonic, amplitude, phase)| RippleHarmonic {
            harmonic,
            amplitude,
            phase,
        })
        .collect();
        PlantParams {
            mass: self.m,
            friction: FrictionParams {
                fc: self.fc,
                fv: self.fv,
                fs: self.fs,
                vs: self.vs,
                c1: self.c1,
                omega: self.omega,
            },
            ripple: Ripple {
                period: self.ripple_period,
                harmonics,
            },
        }
    }

    /// The plant these parameters give, at `state`, after every parameter check.
    fn plant(&self, state: PlantState) -> Result<Plant, String> {
        let substeps = u32::try_from(self.substeps).map_err(|_| {
            format!(
                "invalid parameter `substeps` = {}: must be >= 1",
                self.substeps
            )
        })?;
        let config = IntegratorConfig {
            substeps,
            mode: IntegrationMode::Adaptive,
        };
        Plant::new(self.plant_params(), config, self.ts, state).map_err(|e| e.to_string())
    }
}

/// The plant FMU's model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ClmPlant {
    pub(crate) params: Parameters,
    /// The held input force [N].
    pub(crate) u: f64,
    /// Built by `exit_initialization`.
    plant: Option<Plant>,
}

impl ClmPlant {
    pub(crate) fn state(&self) -> PlantState {
        self.plant.as_ref().map_or(
            PlantState {
                y: self.params.y0,
                v: self.params.v0,
            },
            Plant::state,
        )
    }
}

/// Units: SI exponents `[kg, m, s, A, K, mol, cd, rad]`; positions are shown in mm or um,
/// the chunk length in ms.
const UNITS: &[UnitDef] = &[
    UnitDef::new("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("m", [0, 1, 0, 0, 0, 0, 0, 0]).display(&[("mm", 1e3), ("um", 1e6)]),
    UnitDef::new("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    UnitDef::new("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
    UnitDef::new("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0]),
    UnitDef::new("rad/m", [0, -1, 0, 0, 0, 0, 0, 1]),
    UnitDef::new("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
    UnitDef::new("s", [0, 0, 1, 0, 0, 0, 0, 0]).display(&[("ms", 1e3)]),
];

impl Model for ClmPlant {
    const INFO: ModelInfo = ModelInfo {
        model_name: "ClmPlant",
        model_identifier: "ClmPlant",
        description: "Coreless linear motor: m*ddy = u - F_fric(dy, y) - F_rip(y) with Coulomb, viscous, \
                      Stribeck and position-sinusoid friction (Bolderman et al. 2021, Table I) and a force ripple",
        author: "pgnn-fmu",
        version: env!("CARGO_PKG_VERSION"),
        copyright: fmu_export::COPYRIGHT,
        license: env!("CARGO_PKG_LICENSE"),
        units: UNITS,
        log_categories: &[],
        default_experiment: DefaultExperimentDef {
            start_time: Some(0.0),
            // The same as the controller's: one nominal cycle at the paper's ts.
            stop_time: Some(pgnn_physics::trajectory::NOMINAL_CYCLE_DURATION),
            tolerance: None,
            step_size: Some(1e-4),
        },
    };

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Self {
            params: Parameters::default(),
            u: 0.0,
            plant: None,
        })
    }

    fn exit_initialization(&mut self, log: &Logger) -> Result<(), String> {
        let p = &self.params;
        let plant = p.plant(PlantState { y: p.y0, v: p.v0 })?;
        log.info(
            "logEvents",
            &format!("plant initialized at y = {} m, v = {} m/s", p.y0, p.v0),
        );
        self.plant = Some(plant);
        Ok(())
    }

    /// A restored plant must be the one its parameters build (checked as at
    /// initialization: `ts > 0`, a positive mass, ...), at a finite state; the held input
    /// finite. Before initialization only the input is checked, as parameters are checked
    /// when initialization ends.
    fn check_restored(&self) -> Result<(), String> {
        fmu_export::restore::finite("u", &[self.u])?;
        let Some(restored) = &self.plant else {
            return Ok(());
        };
        let state = restored.state();
        fmu_export::restore::finite("the plant state (y, v)", &[state.y, state.v])?;
        let rebuilt = self.params.plant(state)?;
        // Evolving with the state: the sliding direction (the sign of a nonzero velocity;
        // at rest it is decided anew before it is used) and the position force's cache of
        // its sinusoids at a base position (`base_y`, `base`).
        let dynamic: &[&str] = if state.v == 0.0 {
            &["state", "base_y", "base", "dir"]
        } else {
            &["state", "base_y", "base"]
        };
        fmu_export::restore::same_configuration("plant", restored, &rebuilt, dynamic)
    }

    /// Integrates a step of any positive length in chunks of at most `ts`; refuses
    /// (instance unchanged) one of more than [`MAX_SAMPLES_PER_STEP`] chunks.
    fn do_step(&mut self, _t: f64, h: f64, _log: &Logger) -> Result<(), StepError> {
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| StepError::Error("doStep before initialization".into()))?;
        // The chunks `Plant::advance` integrates (NaN-safe: a non-finite count is refused).
        let ts = plant.ts();
        let samples = (h / ts - 1e-9).ceil();
        if !(samples <= MAX_SAMPLES_PER_STEP as f64) {
            return Err(StepError::Error(format!(
                "communication step {h} s would integrate {samples:e} samples of ts = {ts} s; at \
                 most {MAX_SAMPLES_PER_STEP:e} samples per step are allowed"
            )));
        }
        plant.advance(self.u, h);
        let s = plant.state();
        if !(s.y.is_finite() && s.v.is_finite()) {
            return Err(StepError::Error(format!(
                "the state diverged (y = {}, v = {}); is the input force finite and bounded?",
                s.y, s.v
            )));
        }
        Ok(())
    }
}
