//! The sampled-data controller of Fig. 2 on its own: feedback plus feedforward plus
//! optional dither, with an optional force limit. The in-process closed loop and the
//! controller FMU both run this one implementation, which is why they agree bit for
//! bit.
//!
//! A sample is read, then committed: [`Controller::output`] computes `u[k]` from
//! `y[k]` and the reference window without changing anything (an FMU's outputs at a
//! communication point depend on the inputs set at that point), and
//! [`Controller::advance`] commits the sample (feedback state, the feedforward's
//! `u(t-1)`, the dither's hold counter), as `fmi2DoStep` does.

use serde::{Deserialize, Serialize};

use crate::dither::Dither;
use crate::feedback::FeedbackController;
use crate::feedforward::{InverseModel, RecursiveFeedforward, Window};

/// The controller's signals at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControllerOutput {
    /// Tracking error `e = r - y` \[m\].
    pub e: f64,
    /// Feedback force \[N\].
    pub u_fb: f64,
    /// Feedforward force \[N\].
    pub u_ff: f64,
    /// Dither \[N\].
    pub dither: f64,
    /// Total force, saturated at the force limit \[N\].
    pub u: f64,
}

/// Feedback + recursive feedforward + dither.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Controller<M> {
    feedback: FeedbackController,
    feedforward: RecursiveFeedforward<M>,
    dither: Option<Dither>,
    force_limit: f64,
}

impl<M: InverseModel> Controller<M> {
    /// No dither, no force limit.
    pub fn new(feedback: FeedbackController, feedforward: M) -> Self {
        Self {
            feedback,
            feedforward: RecursiveFeedforward::new(feedforward),
            dither: None,
            force_limit: f64::INFINITY,
        }
    }

    /// Adds dither to the output.
    pub fn with_dither(mut self, dither: Dither) -> Self {
        self.dither = Some(dither);
        self
    }

    /// Saturates the total force at `+/- limit` \[N\].
    pub fn with_force_limit(mut self, limit: f64) -> Self {
        self.force_limit = limit;
        self
    }

    /// The feedforward.
    pub fn feedforward(&self) -> &RecursiveFeedforward<M> {
        &self.feedforward
    }

    /// The feedback controller.
    pub fn feedback(&self) -> &FeedbackController {
        &self.feedback
    }

    /// The dither, if any.
    pub fn dither(&self) -> Option<&Dither> {
        self.dither.as_ref()
    }

    /// The signals of this sample for reference window `w` and measurement `y`.
    #[inline]
    pub fn output(&self, w: &Window, y: f64) -> ControllerOutput {
        let e = w.now - y;
        let u_fb = self.feedback.output(e);
        let u_ff = self.feedforward.output(w);
        let dither = self.dither.as_ref().map_or(0.0, Dither::value);
        let u = (u_fb + u_ff + dither).clamp(-self.force_limit, self.force_limit);
        ControllerOutput {
            e,
            u_fb,
            u_ff,
            dither,
            u,
        }
    }

    /// Commits the sample whose signals `out` were computed by [`Self::output`].
    #[inline]
    pub fn advance(&mut self, out: &ControllerOutput) {
        self.feedback.advance(out.e);
        self.feedforward.set_previous(out.u_ff);
        if let Some(d) = self.dither.as_mut() {
            d.advance();
        }
    }
}
