//! The variables of `PgnnController`, each declared once: value reference, table entry
//! (the modelDescription is generated from the table), start value and the model field or
//! computed output it reaches.

use pgnn_models::FeedforwardKind;
use pgnn_physics::feedback::FeedbackSettings;
use pgnn_physics::trajectory::Preset;

use crate::model::PgnnController;
use crate::trajectory::Trajectory;

const NOMINAL: pgnn_physics::trajectory::MotionLimits = Preset::Nominal.limits();

fmu_export::variables! {
    model PgnnController;
    mod vr;
    Y: Real("y", 0, Input, Continuous)
        .start(0.0)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("Measured position y(t_k), set at each communication point before reading u; held over the step")
        => get(|m| m.y), set(|m, v| m.set_input(|m| m.y = v));
    R_NEXT: Real("r_next", 1, Input, Continuous)
        .start(0.0)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("External reference one sample ahead, r(t_k + ts); used only when trajectory = \"external\"")
        => get(|m| m.r_next), set(|m, v| m.set_input(|m| m.r_next = v));
    U: Real("u", 2, Output, Discrete)
        .unit("N")
        .quantity("Force")
        .describe("Total force u = u_fb + u_ff + dither, saturated at force_limit; held over the step")
        .depends_on(&["y", "r_next"])
        => get(|m| m.current().1.u);
    U_FF: Real("u_ff", 3, Output, Discrete)
        .unit("N")
        .quantity("Force")
        .describe("Feedforward force (recursive inverse model, eq. (7) of the paper)")
        .depends_on(&["r_next"])
        => get(|m| m.current().1.u_ff);
    U_FB: Real("u_fb", 4, Output, Discrete)
        .unit("N")
        .quantity("Force")
        .describe("Feedback force of the PID (series form of eq. (3) of the paper, Tustin at ts)")
        .depends_on(&["y"])
        => get(|m| m.current().1.u_fb);
    R: Real("r", 5, Output, Discrete)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("Reference position r(t_k)")
        => get(|m| m.current().0.now);
    E: Real("e", 6, Output, Discrete)
        .unit("m")
        .quantity("Length")
        .display_unit("um")
        .describe("Tracking error e = r - y")
        .depends_on(&["y"])
        => get(|m| m.current().1.e);
    DITHER: Real("dither", 7, Output, Discrete)
        .unit("N")
        .quantity("Force")
        .describe("Dither added to u")
        => get(|m| m.current().1.dither);
    /// Enumerations are set and read as Integers, so they are numbered with the Integers.
    FEEDFORWARD: Enumeration<FeedforwardKind>("feedforward", 2, Parameter, Fixed)
        .start(FeedforwardKind::Default)
        .describe("Feedforward: default (the model this FMU ships, resources/feedforward.json), none, mass, friction, ideal (the default FMU ships resources/mass.json, friction.json, ideal.json), nnarx, pgnn1 or pgnn2 (these need model_file, made by pgnn train, unless the FMU ships resources/<kind>.json)")
        => params.feedforward;
    MODEL_FILE: String("model_file", 1, Parameter, Fixed)
        .start("")
        .describe("Feedforward model file (JSON); empty: resources/<feedforward>.json of this FMU; relative paths are looked up in resources/ first")
        => params.model_file;
    TRAJECTORY: Enumeration<Trajectory>("trajectory", 3, Parameter, Fixed)
        .start(Trajectory::Nominal)
        .describe("Reference: nominal, fast, slow (the paper's presets), custom (the max_* parameters) or external (input r_next)")
        => params.trajectory;
    DISTANCE: Real("distance", 10, Parameter, Fixed)
        .start(NOMINAL.distance)
        .unit("m")
        .describe("Stroke of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)")
        => params.distance;
    MAX_VELOCITY: Real("max_velocity", 11, Parameter, Fixed)
        .start(NOMINAL.velocity)
        .unit("m/s")
        .describe("Velocity limit of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)")
        => params.max_velocity;
    MAX_ACCELERATION: Real("max_acceleration", 12, Parameter, Fixed)
        .start(NOMINAL.acceleration)
        .unit("m/s2")
        .describe("Acceleration limit of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)")
        => params.max_acceleration;
    MAX_JERK: Real("max_jerk", 13, Parameter, Fixed)
        .start(NOMINAL.jerk)
        .unit("m/s3")
        .describe("Jerk limit of the custom trajectory (must be > 0 with trajectory = custom, so no min is declared)")
        => params.max_jerk;
    CYCLES: Integer("cycles", 0, Parameter, Fixed)
        .start(1)
        .range(1, 1_000_000)
        .describe("Back-and-forth cycles of the internal trajectory; at rest at 0 afterwards")
        => params.cycles;
    R0: Real("r0", 14, Parameter, Fixed)
        .start(0.0)
        .unit("m")
        .quantity("Length")
        .display_unit("mm")
        .describe("External mode: reference before the start, r(t_0) = r(t_-1) = r(t_-2)")
        => params.r0;
    DITHER_STD: Real("dither_std", 15, Parameter, Fixed)
        .start(0.0)
        .unit("N")
        .min(0.0)
        .describe("Standard deviation of the white-noise dither (identification: 80 N)")
        => params.dither_std;
    DITHER_HOLD: Real("dither_hold", 16, Parameter, Fixed)
        .start(0.01)
        .unit("s")
        .min(0.0)
        .describe("Each dither value is held this long (0.01 s: 100 Hz)")
        => params.dither_hold;
    DITHER_SEED: Integer("dither_seed", 1, Parameter, Fixed)
        .start(0)
        .describe("Seed of the dither generator")
        => params.dither_seed;
    FORCE_LIMIT: Real("force_limit", 17, Parameter, Fixed)
        .start(1e6)
        .unit("N")
        .min(0.0)
        .describe("Saturation of the total force |u|")
        => params.force_limit;
    TS: Real("ts", 18, Parameter, Fixed)
        .start(pgnn_physics::params::TS)
        .unit("s")
        .display_unit("ms")
        .describe("Sample time (must be > 0, so no min is declared) of the controller's grid t_0 + k*ts: a communication step of any length runs every sample instant in it with y held at its start (one at its end belongs to the next step) and between instants the outputs hold the last sample's; at most 1e8 samples per step; with trajectory = \"external\" every step must be one sample")
        => params.ts;
    /// The compiled-in feedback settings are the paper's; an export ships others as
    /// start values (`fmu_export::START_VALUES_FILE`).
    FB_GAIN: Real("fb_gain", 19, Parameter, Fixed)
        .start(FeedbackSettings::PAPER.gain)
        .unit("N/m")
        .describe("Gain K of the PID feedback (must be > 0, so no min is declared); m*(2*pi*fb_bandwidth)^2/3 puts the crossover of a mover of mass m at fb_bandwidth (6600: the paper's 19.96 kg at 5 Hz)")
        => params.fb_gain;
    FB_BANDWIDTH: Real("fb_bandwidth", 20, Parameter, Fixed)
        .start(FeedbackSettings::PAPER.bandwidth)
        .unit("Hz")
        .describe("Bandwidth fb of the PID feedback (must be > 0, so no min is declared, and at most 1/(120*ts)): integrator zero at fb/6, lead zero at fb/3, lead pole at 3*fb, low-pass at 6*fb")
        => params.fb_bandwidth;
}
