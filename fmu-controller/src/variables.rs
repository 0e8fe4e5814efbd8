//! The variable table of `PgnnController`: every variable declared once; the
//! modelDescription is generated from it.

use fmu_export::{Causality, EnumType, UnitDef, Variability, Variable};
use pgnn_physics::feedback::FeedbackSettings;
use pgnn_physics::params::TS;
use pgnn_physics::trajectory::Preset;

/// Value references, per base type.
pub mod vr {
    // Real
    pub const Y: u32 = 0;
    pub const R_NEXT: u32 = 1;
    pub const U: u32 = 2;
    pub const U_FF: u32 = 3;
    pub const U_FB: u32 = 4;
    pub const R: u32 = 5;
    pub const E: u32 = 6;
    pub const DITHER: u32 = 7;
    pub const DISTANCE: u32 = 10;
    pub const MAX_VELOCITY: u32 = 11;
    pub const MAX_ACCELERATION: u32 = 12;
    pub const MAX_JERK: u32 = 13;
    pub const R0: u32 = 14;
    pub const DITHER_STD: u32 = 15;
    pub const DITHER_HOLD: u32 = 16;
    pub const FORCE_LIMIT: u32 = 17;
    pub const TS: u32 = 18;
    pub const FB_GAIN: u32 = 19;
    pub const FB_BANDWIDTH: u32 = 20;
    // Integer
    pub const CYCLES: u32 = 0;
    pub const DITHER_SEED: u32 = 1;
    // Enumeration (set and read as Integer, so numbered with the Integers)
    pub const FEEDFORWARD: u32 = 2;
    pub const TRAJECTORY: u32 = 3;
    // String
    pub const MODEL_FILE: u32 = 1;
}

/// The `feedforward` choices: `pgnn_models::KINDS`, in that order (a test checks).
pub const FEEDFORWARD_TYPE: EnumType = EnumType {
    name: "Feedforward",
    description: "Feedforward of the controller; the learned kinds (nnarx, pgnn1, pgnn2) need model_file unless the FMU ships resources/<kind>.json",
    items: &[
        (
            "default",
            "The model this FMU ships (resources/feedforward.json; the friction compensator in the default FMU, the exported model in one made by pgnn export)",
        ),
        ("none", "No feedforward"),
        (
            "mass",
            "Mass-acceleration feedforward, eq. (8) (resources/mass.json or model_file)",
        ),
        (
            "friction",
            "Friction compensator: mass, viscous and Coulomb friction (resources/friction.json or model_file)",
        ),
        (
            "ideal",
            "Inverse of the true plant without ripple (resources/ideal.json or model_file)",
        ),
        (
            "nnarx",
            "Learned NNARX network, eq. (9): needs model_file (made by pgnn train --kind nnarx)",
        ),
        (
            "pgnn1",
            "Learned PGNN-I, eq. (10): needs model_file (made by pgnn train --kind pgnn1)",
        ),
        (
            "pgnn2",
            "Learned PGNN-II, eq. (11): needs model_file (made by pgnn train --kind pgnn2)",
        ),
    ],
};

/// The `trajectory` choices.
pub const TRAJECTORY_TYPE: EnumType = EnumType {
    name: "Trajectory",
    description: "Reference of the controller",
    items: &[
        ("nominal", "The paper's nominal back-and-forth motion"),
        ("fast", "The paper's fast motion"),
        ("slow", "The paper's slow motion"),
        (
            "custom",
            "Back-and-forth motion with the limits distance, max_velocity, max_acceleration, max_jerk",
        ),
        (
            "external",
            "From the input r_next (one sample ahead); every communication step must be one sample",
        ),
    ],
};

const PARAM: Causality = Causality::Parameter;
const FIXED: Variability = Variability::Fixed;
const OUT: Causality = Causality::Output;
const DISCRETE: Variability = Variability::Discrete;

/// SI exponents `[kg, m, s, A, K, mol, cd, rad]`; positions and errors are shown in um,
/// sample times in ms.
pub const UNITS: &[UnitDef] = &[
    UnitDef::new("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("m", [0, 1, 0, 0, 0, 0, 0, 0]).display(&[("mm", 1e3), ("um", 1e6)]),
    UnitDef::new("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    UnitDef::new("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("m/s3", [0, 1, -3, 0, 0, 0, 0, 0]),
    UnitDef::new("s", [0, 0, 1, 0, 0, 0, 0, 0]).display(&[("ms", 1e3)]),
    UnitDef::new("N/m", [1, 0, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("Hz", [0, 0, -1, 0, 0, 0, 0, 0]),
];

const NOMINAL: pgnn_physics::trajectory::MotionLimits = Preset::Nominal.limits();

/// The table, in `<ModelVariables>` order.
pub const VARIABLES: &[Variable] = &[
    Variable::real("y", vr::Y, Causality::Input, Variability::Continuous)
        .start(0.0)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("Measured position y(t_k), set at each communication point before reading u; held over the step"),
    Variable::real("r_next", vr::R_NEXT, Causality::Input, Variability::Continuous)
        .start(0.0)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("External reference one sample ahead, r(t_k + ts); used only when trajectory = \"external\""),
    Variable::real("u", vr::U, OUT, DISCRETE)
        .unit("N")
        .quantity("Force")
        .describe("Total force u = u_fb + u_ff + dither, saturated at force_limit; held over the step")
        .depends_on(&["y", "r_next"]),
    Variable::real("u_ff", vr::U_FF, OUT, DISCRETE)
        .unit("N")
        .quantity("Force")
        .describe("Feedforward force (recursive inverse model, eq. (7) of the paper)")
        .depends_on(&["r_next"]),
    Variable::real("u_fb", vr::U_FB, OUT, DISCRETE)
        .unit("N")
        .quantity("Force")
        .describe("Feedback force of the PID (series form of eq. (3) of the paper, Tustin at ts)")
        .depends_on(&["y"]),
    Variable::real("r", vr::R, OUT, DISCRETE)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("Reference position r(t_k)"),
    Variable::real("e", vr::E, OUT, DISCRETE)
        .unit("m")
        .quantity("Length")
        .display_unit("um")
        .describe("Tracking error e = r - y")
        .depends_on(&["y"]),
    Variable::real("dither", vr::DITHER, OUT, DISCRETE).unit("N").quantity("Force").describe("Dither added to u"),
    Variable::enumeration("feedforward", vr::FEEDFORWARD, PARAM, FIXED, &FEEDFORWARD_TYPE)
        .start_item("default")
        .describe("Feedforward: default (the model this FMU ships, resources/feedforward.json), none, mass, friction, ideal (the default FMU ships resources/mass.json, friction.json, ideal.json), nnarx, pgnn1 or pgnn2 (these need model_file, made by pgnn train, unless the FMU ships resources/<kind>.json)"),
    Variable::string("model_file", vr::MODEL_FILE, PARAM, FIXED)
        .start_string("")
        .describe("Feedforward model file (JSON); empty: resources/<feedforward>.json of this FMU; relative paths are looked up in resources/ first"),
    Variable::enumeration("trajectory", vr::TRAJECTORY, PARAM, FIXED, &TRAJECTORY_TYPE)
        .start_item("nominal")
        .describe("Reference: nominal, fast, slow (the paper's presets), custom (the max_* parameters) or external (input r_next)"),
    Variable::real("distance", vr::DISTANCE, PARAM, FIXED).start(NOMINAL.distance).unit("m").describe("Stroke of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)"),
    Variable::real("max_velocity", vr::MAX_VELOCITY, PARAM, FIXED).start(NOMINAL.velocity).unit("m/s").describe("Velocity limit of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)"),
    Variable::real("max_acceleration", vr::MAX_ACCELERATION, PARAM, FIXED).start(NOMINAL.acceleration).unit("m/s2").describe("Acceleration limit of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)"),
    Variable::real("max_jerk", vr::MAX_JERK, PARAM, FIXED).start(NOMINAL.jerk).unit("m/s3").describe("Jerk limit of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)"),
    Variable::integer("cycles", vr::CYCLES, PARAM, FIXED)
        .start_integer(1)
        .integer_range(1, 1_000_000)
        .describe("Back-and-forth cycles of the internal trajectory; at rest at 0 afterwards"),
    Variable::real("r0", vr::R0, PARAM, FIXED).start(0.0).unit("m").quantity("Length").display_unit("mm").describe("External mode: reference before the start, r(t_0) = r(t_-1) = r(t_-2)"),
    Variable::real("dither_std", vr::DITHER_STD, PARAM, FIXED).start(0.0).unit("N").min(0.0).describe("Standard deviation of the white-noise dither (identification: 80 N)"),
    Variable::real("dither_hold", vr::DITHER_HOLD, PARAM, FIXED).start(0.01).unit("s").min(0.0).describe("Each dither value is held this long (0.01 s: 100 Hz)"),
    Variable::integer("dither_seed", vr::DITHER_SEED, PARAM, FIXED).start_integer(0).describe("Seed of the dither generator"),
    Variable::real("force_limit", vr::FORCE_LIMIT, PARAM, FIXED).start(1e6).unit("N").min(0.0).describe("Saturation of the total force |u|"),
    Variable::real("ts", vr::TS, PARAM, FIXED)
        .start(TS)
        .unit("s")
        .display_unit("ms")
        .describe("Sample time (must be > 0, so no min is declared) of the controller's grid t_0 + k*ts: a communication step of any length runs every sample instant in it with y held at its start (one at its end belongs to the next step) and between instants the outputs hold the last sample's; at most 1e8 samples per step; with trajectory = \"external\" every step must be one sample"),
    Variable::real("fb_gain", vr::FB_GAIN, PARAM, FIXED)
        .start(FeedbackSettings::PAPER.gain)
        .unit("N/m")
        .describe("Gain K of the PID feedback (must be > 0, so no min is declared); m*(2*pi*fb_bandwidth)^2/3 puts the crossover of a mover of mass m at fb_bandwidth (6600: the paper's 19.96 kg at 5 Hz)"),
    Variable::real("fb_bandwidth", vr::FB_BANDWIDTH, PARAM, FIXED)
        .start(FeedbackSettings::PAPER.bandwidth)
        .unit("Hz")
        .describe("Bandwidth fb of the PID feedback (must be > 0, so no min is declared, and at most 1/(120*ts)): integrator zero at fb/6, lead zero at fb/3, lead pole at 3*fb, low-pass at 6*fb"),
];
