//! The variable table of `ClmPlant`: every variable declared once; the modelDescription
//! is generated from it.

use fmu_export::{Causality, UnitDef, Variability, Variable};
use pgnn_physics::params::{FrictionParams, Ripple, TS};
use pgnn_physics::plant::IntegratorConfig;

/// Value references (Real unless noted).
pub mod vr {
    pub const U: u32 = 0;
    pub const Y: u32 = 1;
    pub const V: u32 = 2;
    pub const M: u32 = 10;
    pub const FC: u32 = 11;
    pub const FV: u32 = 12;
    pub const FS: u32 = 13;
    pub const VS: u32 = 14;
    pub const C1: u32 = 15;
    pub const OMEGA: u32 = 16;
    pub const RIPPLE_PERIOD: u32 = 20;
    pub const RIPPLE_A1: u32 = 21;
    pub const RIPPLE_PHI1: u32 = 22;
    pub const RIPPLE_A2: u32 = 23;
    pub const RIPPLE_PHI2: u32 = 24;
    pub const Y0: u32 = 30;
    pub const V0: u32 = 31;
    pub const TS: u32 = 32;
    /// Integer.
    pub const SUBSTEPS: u32 = 0;
}

const F: FrictionParams = FrictionParams::TABLE_I;
const PARAM: Causality = Causality::Parameter;
const FIXED: Variability = Variability::Fixed;

const fn param(
    name: &'static str,
    vr: u32,
    start: f64,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    Variable::real(name, vr, PARAM, FIXED)
        .start(start)
        .unit(unit)
        .describe(description)
}

/// Units: SI exponents `[kg, m, s, A, K, mol, cd, rad]`; positions are shown in mm or um,
/// the chunk length in ms.
pub const UNITS: &[UnitDef] = &[
    UnitDef::new("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("m", [0, 1, 0, 0, 0, 0, 0, 0]).display(&[("mm", 1e3), ("um", 1e6)]),
    UnitDef::new("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    UnitDef::new("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
    UnitDef::new("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0]),
    UnitDef::new("rad/m", [0, -1, 0, 0, 0, 0, 0, 1]),
    UnitDef::new("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
    UnitDef::new("s", [0, 0, 1, 0, 0, 0, 0, 0]).display(&[("ms", 1e3)]),
];

/// The table, in `<ModelVariables>` order.
pub const VARIABLES: &[Variable] = &[
    Variable::real("u", vr::U, Causality::Input, Variability::Continuous)
        .start(0.0)
        .unit("N")
        .quantity("Force")
        .describe("Motor force, held constant over each communication step (ZOH)"),
    Variable::real("y", vr::Y, Causality::Output, Variability::Continuous)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("Position of the mover at the communication point"),
    Variable::real("v", vr::V, Causality::Output, Variability::Continuous)
        .unit("m/s")
        .quantity("Velocity")
        .describe("Velocity of the mover at the communication point"),
    param("m", vr::M, 19.96, "kg", "Moving mass (Table I); must be > 0, so no min is declared").quantity("Mass"),
    param("fc", vr::FC, F.fc, "N", "Coulomb friction (Table I)").min(0.0),
    param("fv", vr::FV, F.fv, "N.s/m", "Viscous friction (Table I)").min(0.0),
    param("fs", vr::FS, F.fs, "N", "Static friction: break-away force at rest, >= fc (Table I)").min(0.0),
    param("vs", vr::VS, F.vs, "m/s", "Stribeck velocity (Table I); must be > 0, so no min is declared"),
    param("c1", vr::C1, F.c1, "N", "Amplitude of the position-dependent friction sinusoid (Table I)"),
    param("omega", vr::OMEGA, F.omega, "rad/m", "Spatial frequency of the friction sinusoid (Table I)"),
    param("ripple_period", vr::RIPPLE_PERIOD, Ripple::DEFAULT_PERIOD, "m", "Magnet pitch: period of the force ripple in position; must be > 0, so no min is declared"),
    param("ripple_a1", vr::RIPPLE_A1, Ripple::DEFAULT_AMPLITUDE, "N", "Amplitude of the ripple's fundamental"),
    param("ripple_phi1", vr::RIPPLE_PHI1, 0.0, "rad", "Phase of the ripple's fundamental"),
    param("ripple_a2", vr::RIPPLE_A2, 0.0, "N", "Amplitude of the ripple's second harmonic"),
    param("ripple_phi2", vr::RIPPLE_PHI2, 0.0, "rad", "Phase of the ripple's second harmonic"),
    param("y0", vr::Y0, 0.0, "m", "Initial position").quantity("Length").display_unit("mm"),
    param("v0", vr::V0, 0.0, "m/s", "Initial velocity"),
    param("ts", vr::TS, TS, "s", "Integration chunk: a step of any length is split into chunks of at most ts, each integrated as one ZOH sample; at most 1e8 chunks per step; must be > 0, so no min is declared").display_unit("ms"),
    Variable::integer("substeps", vr::SUBSTEPS, PARAM, FIXED)
        .start_integer(IntegratorConfig::DEFAULT_SUBSTEPS as i32)
        .integer_range(1, 100_000)
        .describe("RK4 sub-steps per chunk near rest (Stribeck zone, break-away, reversals); one step per chunk elsewhere"),
];
