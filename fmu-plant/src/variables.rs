//! The variables of `ClmPlant`, each declared once: value reference, table entry (the
//! modelDescription is generated from the table), start value and the model field or
//! state it reaches.

use pgnn_physics::params::{FrictionParams, Ripple, TS};
use pgnn_physics::plant::IntegratorConfig;

use crate::model::ClmPlant;

const F: FrictionParams = FrictionParams::TABLE_I;

// The variables, in `<ModelVariables>` order (Real unless noted).
fmu_export::variables! {
    model ClmPlant;
    mod vr;
    U: Real("u", 0, Input, Continuous)
        .start(0.0)
        .unit("N")
        .quantity("Force")
        .describe("Motor force, held constant over each communication step (ZOH)")
        => u;
    Y: Real("y", 1, Output, Continuous)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("Position of the mover at the communication point")
        => get(|m| m.state().y);
    V: Real("v", 2, Output, Continuous)
        .unit("m/s")
        .quantity("Velocity")
        .describe("Velocity of the mover at the communication point")
        => get(|m| m.state().v);
    M: Real("m", 10, Parameter, Fixed)
        .start(19.96)
        .unit("kg")
        .describe("Moving mass (Table I); must be > 0, so no min is declared")
        .quantity("Mass")
        => params.m;
    FC: Real("fc", 11, Parameter, Fixed)
        .start(F.fc)
        .unit("N")
        .describe("Coulomb friction (Table I)")
        .min(0.0)
        => params.fc;
    FV: Real("fv", 12, Parameter, Fixed)
        .start(F.fv)
        .unit("N.s/m")
        .describe("Viscous friction (Table I)")
        .min(0.0)
        => params.fv;
    FS: Real("fs", 13, Parameter, Fixed)
        .start(F.fs)
        .unit("N")
        .describe("Static friction: break-away force at rest, >= fc (Table I)")
        .min(0.0)
        => params.fs;
    VS: Real("vs", 14, Parameter, Fixed)
        .start(F.vs)
        .unit("m/s")
        .describe("Stribeck velocity (Table I); must be > 0, so no min is declared")
        => params.vs;
    C1: Real("c1", 15, Parameter, Fixed)
        .start(F.c1)
        .unit("N")
        .describe("Amplitude of the position-dependent friction sinusoid (Table I)")
        => params.c1;
    OMEGA: Real("omega", 16, Parameter, Fixed)
        .start(F.omega)
        .unit("rad/m")
        .describe("Spatial frequency of the friction sinusoid (Table I)")
        => params.omega;
    RIPPLE_PERIOD: Real("ripple_period", 20, Parameter, Fixed)
        .start(Ripple::DEFAULT_PERIOD)
        .unit("m")
        .describe("Magnet pitch: period of the force ripple in position; must be > 0, so no min is declared")
        => params.ripple_period;
    RIPPLE_A1: Real("ripple_a1", 21, Parameter, Fixed)
        .start(Ripple::DEFAULT_AMPLITUDE)
        .unit("N")
        .describe("Amplitude of the ripple's fundamental")
        => params.ripple_a1;
    RIPPLE_PHI1: Real("ripple_phi1", 22, Parameter, Fixed)
        .start(0.0)
        .unit("rad")
        .describe("Phase of the ripple's fundamental")
        => params.ripple_phi1;
    RIPPLE_A2: Real("ripple_a2", 23, Parameter, Fixed)
        .start(0.0)
        .unit("N")
        .describe("Amplitude of the ripple's second harmonic")
        => params.ripple_a2;
    RIPPLE_PHI2: Real("ripple_phi2", 24, Parameter, Fixed)
        .start(0.0)
        .unit("rad")
        .describe("Phase of the ripple's second harmonic")
        => params.ripple_phi2;
    Y0: Real("y0", 30, Parameter, Fixed)
        .start(0.0)
        .unit("m")
        .describe("Initial position")
        .quantity("Length").display_unit("mm")
        => params.y0;
    V0: Real("v0", 31, Parameter, Fixed)
        .start(0.0)
        .unit("m/s")
        .describe("Initial velocity")
        => params.v0;
    TS: Real("ts", 32, Parameter, Fixed)
        .start(TS)
        .unit("s")
        .describe("Integration chunk: a step of any length is split into chunks of at most ts, each integrated as one ZOH sample; at most 1e8 chunks per step; must be > 0, so no min is declared")
        .display_unit("ms")
        => params.ts;
    /// Integer.
    SUBSTEPS: Integer("substeps", 0, Parameter, Fixed)
        .start(IntegratorConfig::DEFAULT_SUBSTEPS as i32)
        .range(1, 100_000)
        .describe("RK4 sub-steps per chunk near rest (Stribeck zone, break-away, reversals); one step per chunk elsewhere")
        => params.substeps;
}
