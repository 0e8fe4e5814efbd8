//! The sampled-data loop of the paper's Fig. 2, in process. One [`ClosedLoop::step`]
//! is one sample `k`:
//! 1. sample `y[k]`, error `e[k] = r[k] - y[k]`;
//! 2. feedback `u_fb[k]` (direct feedthrough of `e[k]`), feedforward `u_ff[k]` from
//!    `r[k+1], r[k], r[k-1], r[k-2]` and its own `u_ff[k-1]`, dither `d[k]`;
//! 3. `u[k] = u_fb + u_ff + d` (optionally saturated), held over the sample (ZOH);
//! 4. the plant advances to `y[k+1]`.

use serde::{Deserialize, Serialize};

use crate::controller::Controller;
use crate::dither::Dither;
use crate::feedback::FeedbackController;
use crate::feedforward::{InverseModel, Window};
use crate::measurement::Encoder;
use crate::plant::Plant;
use crate::trajectory::BackAndForth;

/// What happened at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoopSample {
    /// Time `k*Ts` \[s\].
    pub t: f64,
    /// Reference `r[k]` \[m\].
    pub r: f64,
    /// Measured position `y[k]` \[m\] (the true position unless the loop has an
    /// encoder).
    pub y: f64,
    /// Tracking error `e[k] = r[k] - y[k]` \[m\].
    pub e: f64,
    /// Feedforward force \[N\].
    pub u_ff: f64,
    /// Feedback force \[N\].
    pub u_fb: f64,
    /// Dither \[N\].
    pub dither: f64,
    /// Total force applied to the plant over the sample \[N\].
    pub u: f64,
}

/// Recorded signals of a run, one entry per sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Time \[s\].
    pub t: Vec<f64>,
    /// Reference \[m\].
    pub r: Vec<f64>,
    /// Measured position \[m\].
    pub y: Vec<f64>,
    /// Tracking error \[m\].
    pub e: Vec<f64>,
    /// Feedforward \[N\].
    pub u_ff: Vec<f64>,
    /// Feedback \[N\].
    pub u_fb: Vec<f64>,
    /// Total plant input \[N\].
    pub u: Vec<f64>,
}

impl Trace {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            t: v(),
            r: v(),
            y: v(),
            e: v(),
            u_ff: v(),
            u_fb: v(),
            u: v(),
        }
    }

    fn push(&mut self, s: &LoopSample) {
        self.t.push(s.t);
        self.r.push(s.r);
        self.y.push(s.y);
        self.e.push(s.e);
        self.u_ff.push(s.u_ff);
        self.u_fb.push(s.u_fb);
        self.u.push(s.u);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Mean absolute tracking error over samples `range` \[m\].
    pub fn mae(&self, range: std::ops::Range<usize>) -> f64 {
        let e = &self.e[range];
        e.iter().map(|x| x.abs()).sum::<f64>() / e.len() as f64
    }

    /// The MAE of the whole trace in micrometres, the unit of the paper's Table III.
    pub fn mae_um(&self) -> f64 {
        self.mae(0..self.len()) * 1e6
    }
}

/// A reference known in advance, as the feedforward needs `r[k+1]`; held at its first
/// value before the start and at its last value after the end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Reference {
    /// Explicit samples (at least one).
    Samples(Vec<f64>),
    /// `cycles` back-and-forth cycles, evaluated on demand (no sample storage: the
    /// controller FMU's state stays small).
    Cycles {
        /// The cycle.
        cycle: Box<BackAndForth>,
        /// How many.
        cycles: u64,
    },
}

impl Reference {
    /// A sampled reference (at least one sample).
    pub fn new(r: Vec<f64>) -> Self {
        assert!(!r.is_empty(), "a reference needs at least one sample");
        Self::Samples(r)
    }

    /// `cycles` (>= 1) back-and-forth cycles; the same values as
    /// `Reference::new(cycle.positions(cycles))`.
    pub fn cycles(cycle: BackAndForth, cycles: u64) -> Self {
        assert!(cycles >= 1, "at least one cycle");
        Self::Cycles {
            cycle: Box::new(cycle),
            cycles,
        }
    }

    /// `r[k]` for any `k`, held outside the samples.
    #[inline]
    pub fn at(&self, k: i64) -> f64 {
        let last = self.len() as i64 - 1;
        let k = k.clamp(0, last) as u64;
        match self {
            Self::Samples(r) => r[k as usize],
            Self::Cycles { cycle, .. } => cycle.at_sample(k).p,
        }
    }

    /// The window `r[k+1], r[k], r[k-1], r[k-2]`.
    #[inline]
    pub fn window(&self, k: i64) -> Window {
        Window {
            next: self.at(k + 1),
            now: self.at(k),
            prev: self.at(k - 1),
            prev2: self.at(k - 2),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        match self {
            Self::Samples(r) => r.len(),
            Self::Cycles { cycle, cycles } => (cycle.cycle_samples() * cycles) as usize,
        }
    }

    /// Never empty.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// The closed loop, generic over the feedforward model (static dispatch keeps the
/// sample loop at tens of millions of samples per second).
#[derive(Debug, Clone)]
pub struct ClosedLoop<M> {
    plant: Plant,
    controller: Controller<M>,
    reference: Reference,
    encoder: Option<Encoder>,
    k: i64,
}

impl<M: InverseModel> ClosedLoop<M> {
    /// A loop at sample 0.
    pub fn new(
        plant: Plant,
        feedback: FeedbackController,
        feedforward: M,
        reference: Reference,
    ) -> Self {
        Self {
            plant,
            controller: Controller::new(feedback, feedforward),
            reference,
            encoder: None,
            k: 0,
        }
    }

    /// Measures the position through `encoder` (quantization and noise,
    /// [`crate::measurement`]): the controller and the trace see the measured position.
    pub fn with_encoder(mut self, encoder: Encoder) -> Self {
        self.encoder = Some(encoder);
        self
    }

    /// Adds dither to the plant input.
    pub fn with_dither(mut self, dither: Dither) -> Self {
        self.controller = self.controller.with_dither(dither);
        self
    }

    /// Saturates the total force at `+/- limit` \[N\].
    pub fn with_force_limit(mut self, limit: f64) -> Self {
        self.controller = self.controller.with_force_limit(limit);
        self
    }

    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// One sample of the loop.
    #[inline]
    pub fn step(&mut self) -> LoopSample {
        let k = self.k;
        let ts = self.plant.ts();
        let w = self.reference.window(k);
        let y = match &mut self.encoder {
            None => self.plant.y(),
            Some(encoder) => {
                let y = encoder.measure(self.plant.y());
                encoder.advance();
                y
            }
        };
        let out = self.controller.output(&w, y);
        self.controller.advance(&out);
        self.plant.step(out.u);
        self.k += 1;
        LoopSample {
            t: k as f64 * ts,
            r: w.now,
            y,
            e: out.e,
            u_ff: out.u_ff,
            u_fb: out.u_fb,
            dither: out.dither,
            u: out.u,
        }
    }

    /// Runs `n` samples and records them.
    pub fn run(&mut self, n: usize) -> Trace {
        let mut trace = Trace::with_capacity(n);
        for _ in 0..n {
            let s = self.step();
            trace.push(&s);
        }
        trace
    }
}
