//! The `PgnnController` model: parameters until initialization, then a
//! `pgnn_physics::controller::Controller` stepping sample by sample.

use std::cell::Cell;
use std::path::{Path, PathBuf};

use fmu_export::{
    DefaultExperimentDef, InstantiateContext, Logger, Model, ModelInfo, StepError, UnitDef,
};
use pgnn_models::shipped::{derived_guid, resource_files};
use pgnn_models::{FeedforwardKind, FeedforwardModel};
use pgnn_physics::closed_loop::Reference;
use pgnn_physics::controller::{Controller, ControllerOutput};
use pgnn_physics::dither::{Dither, DitherConfig};
use pgnn_physics::feedback::{FeedbackController, FeedbackSettings};
use pgnn_physics::feedforward::Window;
use pgnn_physics::trajectory::{BackAndForth, MotionLimits};
use serde::{Deserialize, Serialize};

use crate::sample_grid::{self, MAX_SAMPLES_PER_STEP, TooManySamples};
use crate::trajectory::Trajectory;

/// The largest sample index a restored state may hold (2^53).
const MAX_SAMPLE_INDEX: i64 = 1 << 53;

/// The parameters, as set before initialization (their declarations are in
/// `variables.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub(crate) struct Parameters {
    pub(crate) feedforward: FeedforwardKind,
    pub(crate) model_file: String,
    pub(crate) trajectory: Trajectory,
    pub(crate) distance: f64,
    pub(crate) max_velocity: f64,
    pub(crate) max_acceleration: f64,
    pub(crate) max_jerk: f64,
    pub(crate) cycles: i32,
    pub(crate) r0: f64,
    pub(crate) dither_std: f64,
    pub(crate) dither_hold: f64,
    pub(crate) dither_seed: i32,
    pub(crate) force_limit: f64,
    pub(crate) ts: f64,
    pub(crate) fb_gain: f64,
    pub(crate) fb_bandwidth: f64,
}

impl Parameters {
    /// The feedback controller, after the checks of `ts` and the feedback settings.
    fn feedback(&self) -> Result<FeedbackController, String> {
        if !(self.ts > 0.0) {
            return Err(format!("invalid parameter `ts` = {}: must be > 0", self.ts));
        }
        let settings = FeedbackSettings {
            gain: self.fb_gain,
            bandwidth: self.fb_bandwidth,
        };
        FeedbackController::new(&settings, self.ts).map_err(|e| e.to_string())
    }

    /// The internal reference, or `None` in external mode.
    fn reference(&self) -> Result<Option<Reference>, String> {
        let cycles = u64::try_from(self.cycles)
            .ok()
            .filter(|&c| c >= 1)
            .ok_or_else(|| format!("invalid parameter `cycles` = {}: must be >= 1", self.cycles))?;
        let cycle = match (self.trajectory, self.trajectory.preset()) {
            (Trajectory::External, _) => return Ok(None),
            (_, Some(preset)) => BackAndForth::preset(preset, self.ts),
            (_, None) => BackAndForth::with_limits(
                MotionLimits {
                    distance: self.distance,
                    velocity: self.max_velocity,
                    acceleration: self.max_acceleration,
                    jerk: self.max_jerk,
                },
                self.ts,
            )
            .map_err(|e| e.to_string())?,
        };
        Ok(Some(Reference::cycles(cycle, cycles)))
    }

    fn dither(&self) -> Result<Option<Dither>, String> {
        if self.dither_std == 0.0 {
            return Ok(None);
        }
        let hold = (self.dither_hold / self.ts).round();
        if !(hold >= 1.0 && hold <= f64::from(u32::MAX)) {
            return Err(format!(
                "invalid parameter `dither_hold` = {} s: must be at least one sample (ts = {} s)",
                self.dither_hold, self.ts
            ));
        }
        let config = DitherConfig {
            std_dev: self.dither_std,
            hold_samples: hold as u32,
            seed: u64::from(self.dither_seed as u32),
        };
        Dither::new(config).map(Some).map_err(|e| e.to_string())
    }
}

/// Where the reference comes from once running.
#[derive(Debug, Clone, Serialize, Deserialize)]
enum ReferenceSource {
    /// The trajectory and its window at the current sample, rolled forward by one new
    /// sample per step (one trajectory evaluation per step instead of four).
    Internal(Box<Reference>, Window),
    /// `r(k), r(k-1), r(k-2)`; `r(k+1)` is the input `r_next`.
    External([f64; 3]),
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Running {
    controller: Controller<FeedforwardModel>,
    reference: ReferenceSource,
    /// The first sample not yet run: the current sample at a communication point on its
    /// instant.
    k: i64,
    /// Where the communication point is relative to instant `k`, in samples, in `(-1, 0]`
    /// (see [`sample_grid`]).
    offset: f64,
    /// The signals of the last sample run while the communication point lies between
    /// instants (held until the next instant); `None` at an instant.
    held: Option<(Window, ControllerOutput)>,
    /// A step that is not a whole number of samples has been logged.
    fraction_logged: bool,
}

impl Running {
    fn window(&self, r_next: f64) -> Window {
        match &self.reference {
            ReferenceSource::Internal(_, w) => *w,
            ReferenceSource::External([now, prev, prev2]) => Window {
                next: r_next,
                now: *now,
                prev: *prev,
                prev2: *prev2,
            },
        }
    }

    /// Commits the current sample.
    fn advance(&mut self, w: &Window, out: &ControllerOutput) {
        self.controller.advance(out);
        self.k += 1;
        match &mut self.reference {
            ReferenceSource::External(hist) => *hist = [w.next, w.now, w.prev],
            ReferenceSource::Internal(r, window) => *window = window.shifted(r.at(self.k + 1)),
        }
    }
}

/// SI exponents `[kg, m, s, A, K, mol, cd, rad]`; positions and errors are shown in um,
/// sample times in ms.
const UNITS: &[UnitDef] = &[
    UnitDef::new("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("m", [0, 1, 0, 0, 0, 0, 0, 0]).display(&[("mm", 1e3), ("um", 1e6)]),
    UnitDef::new("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    UnitDef::new("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("m/s3", [0, 1, -3, 0, 0, 0, 0, 0]),
    UnitDef::new("s", [0, 0, 1, 0, 0, 0, 0, 0]).display(&[("ms", 1e3)]),
    UnitDef::new("N/m", [1, 0, -2, 0, 0, 0, 0, 0]),
    UnitDef::new("Hz", [0, 0, -1, 0, 0, 0, 0, 0]),
];

/// The controller FMU's model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PgnnController {
    pub(crate) params: Parameters,
    resources: Option<PathBuf>,
    pub(crate) y: f64,
    pub(crate) r_next: f64,
    running: Option<Running>,
    /// The signals of the current sample for the current inputs: computed once per
    /// communication point, however many outputs the importer reads, and reused by the
    /// step. Cleared by every input change and step (never stale: derived state).
    #[serde(skip)]
    current: Cell<Option<(Window, ControllerOutput)>>,
}

impl PgnnController {
    /// Sets an input: the signals of the current sample are computed anew when next read.
    pub(crate) fn set_input(&mut self, set: impl FnOnce(&mut Self)) -> fmu_export::SetResult {
        self.current.set(None);
        set(self);
        Ok(())
    }

    /// The signals of the current sample and its reference window (zero before
    /// initialization).
    pub(crate) fn current(&self) -> (Window, ControllerOutput) {
        if let Some(c) = self.current.get() {
            return c;
        }
        let c = match &self.running {
            Some(Running { held: Some(c), .. }) => return *c,
            Some(run) => {
                let w = run.window(self.r_next);
                (w, run.controller.output(&w, self.y))
            }
            None => (Window::default(), ControllerOutput::default()),
        };
        if self.running.is_some() {
            self.current.set(Some(c));
        }
        c
    }
}

impl Model for PgnnController {
    const INFO: ModelInfo = ModelInfo {
        model_name: "PgnnController",
        model_identifier: "PgnnController",
        description: "Sampled-data motion controller: corrected PID feedback plus recursive inversion-based \
                      feedforward (none, mass-acceleration, friction compensator, ideal, or the learned NNARX, \
                      PGNN-I, PGNN-II) and optional dither, after Bolderman et al. 2021",
        author: "pgnn-fmu",
        version: env!("CARGO_PKG_VERSION"),
        copyright: fmu_export::COPYRIGHT,
        license: env!("CARGO_PKG_LICENSE"),
        units: UNITS,
        log_categories: &[],
        default_experiment: DefaultExperimentDef {
            start_time: Some(0.0),
            stop_time: Some(pgnn_physics::trajectory::NOMINAL_CYCLE_DURATION),
            tolerance: None,
            step_size: Some(1e-4),
        },
    };

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Self {
            params: Parameters::default(),
            resources: ctx.resources.clone(),
            y: 0.0,
            r_next: 0.0,
            running: None,
            current: Cell::new(None),
        })
    }

    /// An exported controller's GUID: derived from the built-in one and the bytes of every
    /// file in its resources folder (`pgnn_models::shipped`), recomputed here so that
    /// resources changed after the export are refused.
    fn accepts_guid(given: &str, builtin: &str, resources: Option<&Path>) -> bool {
        resources
            .and_then(|dir| resource_files(dir).ok())
            .is_some_and(|files| derived_guid(builtin, &files) == given)
    }

    fn exit_initialization(&mut self, log: &Logger) -> Result<(), String> {
        let p = &self.params;
        let feedback = p.feedback()?;
        let model = pgnn_models::load(
            p.feedforward,
            &p.model_file,
            self.resources.as_deref(),
            p.ts,
        )
        .map_err(|e| e.to_string())?;
        warn_if_uncertified(&model, log);
        let reference = match p.reference()? {
            Some(r) => {
                let w = r.window(0);
                ReferenceSource::Internal(Box::new(r), w)
            }
            None => ReferenceSource::External([p.r0; 3]),
        };
        let mut controller = Controller::new(feedback, model).with_force_limit(p.force_limit);
        if let Some(d) = p.dither()? {
            controller = controller.with_dither(d);
        }
        log.info(
            "logEvents",
            &format!(
                "controller initialized: feedforward {}, trajectory {}, feedback {} N/m at {} Hz",
                p.feedforward, p.trajectory, p.fb_gain, p.fb_bandwidth
            ),
        );
        self.running = Some(Running {
            controller,
            reference,
            k: 0,
            offset: 0.0,
            held: None,
            fraction_logged: false,
        });
        self.current.set(None);
        Ok(())
    }

    /// A restored controller must be the one its parameters build: the parameters pass
    /// the checks of initialization (`ts > 0`, feedback settings, trajectory, dither; the
    /// choices are items of their enums, or the state would not deserialize),
    /// the feedback, dither, force limit and reference are what they give, the
    /// feedforward model is one the model loader accepts for `feedforward` and `ts`
    /// ([`FeedforwardModel::check_fits`]), and the running state is one stepping can
    /// reach (a sample index `k >= 0`, an offset in `(-1, 0]`, finite signals). Before
    /// initialization only the inputs are checked; the rest is checked when it ends.
    fn check_restored(&self) -> Result<(), String> {
        use fmu_export::restore::{finite, same_configuration};
        let p = &self.params;
        finite("y, r_next", &[self.y, self.r_next])?;
        let Some(run) = &self.running else {
            return Ok(());
        };
        let feedback = p.feedback()?;
        let restored = &run.controller;
        let model = restored.feedforward().model();
        model
            .check_fits(p.feedforward, p.ts)
            .map_err(|why| format!("the feedforward model: {why}"))?;
        let mut rebuilt = Controller::new(feedback, model.clone()).with_force_limit(p.force_limit);
        if let Some(d) = p.dither()? {
            rebuilt = rebuilt.with_dither(d);
        }
        // The feedback state, the feedforward's u(t-1) and the dither's generator, hold
        // counter and value evolve.
        same_configuration(
            "controller",
            restored,
            &rebuilt,
            &["x", "u_prev", "rng", "left", "value"],
        )?;
        finite("the feedback state", &restored.feedback().state())?;
        finite(
            "the feedforward's u(t-1)",
            &[restored.feedforward().previous()],
        )?;
        if restored.dither().is_some_and(|d| !d.is_consistent()) {
            return Err("the dither's hold counter or value is out of range".into());
        }
        let window = match (&run.reference, p.reference()?) {
            (ReferenceSource::Internal(r, w), Some(expected)) if **r == expected => *w,
            (ReferenceSource::External(hist), None) => Window {
                next: 0.0,
                now: hist[0],
                prev: hist[1],
                prev2: hist[2],
            },
            _ => return Err("the reference is not the one the trajectory parameters give".into()),
        };
        finite("the reference window", &window_values(&window))?;
        // Past 2^53 samples the time k * ts is no longer exact (and k + 1 would wrap
        // near i64::MAX); 2^53 samples of 1e-4 s are 28,000 years.
        if !(0..=MAX_SAMPLE_INDEX).contains(&run.k) {
            return Err(format!("the sample index k = {} is not in 0..=2^53", run.k));
        }
        if !(run.offset > -1.0 && run.offset <= 0.0) {
            return Err(format!(
                "the offset {} is not in (-1, 0] samples",
                run.offset
            ));
        }
        if let Some((w, out)) = &run.held {
            finite("the held signals", &window_values(w))?;
            finite(
                "the held signals",
                &[out.e, out.u_fb, out.u_ff, out.dither, out.u],
            )?;
        }
        Ok(())
    }

    /// Runs the sample instants in `[t, t + h)` (see the crate docs); refuses (instance
    /// unchanged) a step of more than [`MAX_SAMPLES_PER_STEP`] samples, and in external
    /// mode a step that is not exactly one sample.
    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), StepError> {
        let ts = self.params.ts;
        let (y, r_next) = (self.y, self.r_next);
        let first = self.current.take();
        let run = self
            .running
            .as_mut()
            .ok_or_else(|| StepError::Error("doStep before initialization".into()))?;
        let step = sample_grid::step_samples(run.offset, h, ts).map_err(|TooManySamples(n)| {
            StepError::Error(format!(
                "communication step {h} s would run {n:e} samples of ts = {ts} s; at most \
                 {MAX_SAMPLES_PER_STEP:e} samples per step are allowed"
            ))
        })?;
        if matches!(run.reference, ReferenceSource::External(_))
            && !(step.count == 1 && step.ends_at_instant())
        {
            return Err(StepError::Error(format!(
                "with trajectory = \"external\" every step must be one sample (ts = {ts} s), since \
                 r_next is the reference one sample ahead of the sample the step runs: a longer \
                 step would need it at every instant inside, a shorter or offset one has no \
                 sample it belongs to; got h = {h} s from t = {t} s"
            )));
        }
        if !run.fraction_logged && !sample_grid::is_whole(h, ts) {
            run.fraction_logged = true;
            log.info(
                "logEvents",
                &format!(
                    "communication step {h} s is not a whole number of samples of ts = {ts} s: \
                     each step runs the sample instants inside it with y held at its start, and \
                     between instants the outputs hold the last sample's (logged once)"
                ),
            );
        }
        // The first sample's signals were computed for the inputs at this point if it is an
        // instant; between instants the next sample uses the same held inputs.
        let mut first = if run.held.is_none() { first } else { None };
        let mut last = run.held;
        for _ in 0..step.count {
            let (w, out) = first.take().unwrap_or_else(|| {
                let w = run.window(r_next);
                (w, run.controller.output(&w, y))
            });
            run.advance(&w, &out);
            last = Some((w, out));
        }
        run.offset = step.offset;
        run.held = if step.ends_at_instant() { None } else { last };
        Ok(())
    }
}

/// Logs an fmi2Warning (`logStatusWarning`) when a learned model's recursion is not
/// certified stable (after Bolderman et al. 2023: Lipschitz bound in `u(t-1)` not below 1), with the bound and
/// what it means. The physics baselines are not warned about: their `L = 1` is the exact
/// `-u(t-1)` of eq. (7), whose bounded output rests on the forcing telescoping, which
/// holds by construction; a learned model has no such guarantee.
fn warn_if_uncertified(model: &FeedforwardModel, log: &Logger) {
    let certificate = model.certificate();
    if model.network().is_some() && !certificate.certified {
        log.warning(
            "logStatusWarning",
            &format!(
                "the {} feedforward is not certified stable: {}",
                model.kind(),
                certificate.describe()
            ),
        );
    }
}

/// The four samples of a reference window.
fn window_values(w: &Window) -> [f64; 4] {
    [w.next, w.now, w.prev, w.prev2]
}
