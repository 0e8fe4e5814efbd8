//! Where a communication step falls on the controller's sample grid `t_k = t_0 + k*ts`
//! (`t_0` the first communication point).
//!
//! A communication step `[t, t + h)` runs every sample instant inside it; an instant at the
//! step's end belongs to the next step. Communication points come from importers as
//! floating-point sums (fmpy's `start + n*h`), so "at an instant" means within
//! [`TOLERANCE`] samples of it: a point a few ulps before `t_k` is at `t_k`, not just
//! before it, and a step to it does not run sample `k`.

/// How close, in samples (a tolerance relative to `ts`), a communication point must be to
/// a sample instant to be at it. Far above the rounding of `start + n*h` (1e-11 samples at
/// t = 4 s, ts = 1e-4 s; still 1e-7 at t = 1e5 s) and far below any step a master means.
pub const TOLERANCE: f64 = 1e-6;

/// The most samples one communication step may run: 1e8 (10^4 s of simulated time at the
/// default ts = 1e-4 s, a few seconds of computing). A longer step is refused instead of
/// keeping the importer waiting for minutes or hours (a step of 1e6 s would be 1e10
/// samples).
pub const MAX_SAMPLES_PER_STEP: u64 = 100_000_000;

/// The samples a communication step runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepSamples {
    /// How many samples, from the first one not yet run.
    pub count: u64,
    /// The step ends at a sample instant (the one after the last sample it runs).
    pub ends_at_instant: bool,
}

/// A step that would run more than [`MAX_SAMPLES_PER_STEP`] samples (or a number that is
/// not one: a grid of `ts` so small that the step's end is not finite in samples).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TooManySamples(pub f64);

/// The samples of the step that ends at `end`, on the grid `origin + k*ts`, when the
/// samples before `first` have run.
pub fn step_samples(
    origin: f64,
    ts: f64,
    first: i64,
    end: f64,
) -> Result<StepSamples, TooManySamples> {
    // The step's end in samples; the instant `next` is the first at or after it.
    let at = (end - origin) / ts;
    let next = (at - TOLERANCE).ceil();
    let count = next - first as f64;
    if !(count <= MAX_SAMPLES_PER_STEP as f64) {
        return Err(TooManySamples(count));
    }
    // A step ending before an instant that has already run (only possible within the
    // layer's tolerance on the communication point) runs nothing and ends between instants.
    Ok(StepSamples {
        count: count.max(0.0) as u64,
        ends_at_instant: count >= 0.0 && (at - next).abs() <= TOLERANCE,
    })
}

/// True when `h` is a whole number (at least one) of samples of `ts`.
pub fn is_whole(h: f64, ts: f64) -> bool {
    let samples = h / ts;
    let n = samples.round();
    n >= 1.0 && (samples - n).abs() <= TOLERANCE
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS: f64 = 1e-4;

    fn at(first: i64, end: f64) -> (u64, bool) {
        let s = step_samples(0.0, TS, first, end).unwrap();
        (s.count, s.ends_at_instant)
    }

    #[test]
    fn an_instant_at_the_end_of_a_step_belongs_to_the_next_step() {
        assert_eq!(at(0, TS), (1, true));
        assert_eq!(at(0, 10.0 * TS), (10, true));
        // fmpy's points `n*h` a few ulps either side of the instants.
        for n in [1_i64, 7, 39_340, 10_000_000] {
            let end = n as f64 * TS;
            for e in [end.next_down(), end, end.next_up()] {
                assert_eq!(at(n - 1, e), (1, true), "n = {n}, end = {e:e}");
            }
        }
    }

    #[test]
    fn a_step_of_a_fraction_runs_the_instants_inside_it() {
        // [0, 3.7 ts): instants 0, 1, 2, 3; [3.7, 7.4): 4, 5, 6, 7; [7.4, 11.1): 8, 9, 10, 11.
        assert_eq!(at(0, 3.7 * TS), (4, false));
        assert_eq!(at(4, 7.4 * TS), (4, false));
        assert_eq!(at(8, 11.1 * TS), (4, false));
        // [0.5, 1): none; [1, 1.5): instant 1.
        assert_eq!(at(1, 1.0 * TS), (0, true));
        assert_eq!(at(1, 1.5 * TS), (1, false));
        // From between instants to an instant: [1.5, 3) runs instant 2 only.
        assert_eq!(at(2, 3.0 * TS), (1, true));
        // Within the tolerance of an instant counts as at it; beyond it, past it.
        assert_eq!(at(0, (1.0 + 0.5 * TOLERANCE) * TS), (1, true));
        assert_eq!(at(0, (1.0 + 2.0 * TOLERANCE) * TS), (2, false));
        assert_eq!(at(0, (1.0 - 2.0 * TOLERANCE) * TS), (1, false));
    }

    #[test]
    fn the_grid_starts_at_the_origin() {
        let s = step_samples(5.0, TS, 0, 5.0 + 2.5 * TS).unwrap();
        assert_eq!((s.count, s.ends_at_instant), (3, false));
    }

    #[test]
    fn steps_beyond_the_bound_or_with_a_vanishing_ts_are_refused() {
        let max = MAX_SAMPLES_PER_STEP as f64;
        assert_eq!(at(0, max * TS), (MAX_SAMPLES_PER_STEP, true));
        assert_eq!(
            step_samples(0.0, TS, 0, 1e6),
            Err(TooManySamples((1e6 / TS - TOLERANCE).ceil()))
        );
        assert!(step_samples(0.0, 0.0, 0, 1.0).is_err());
        assert!(step_samples(0.0, 1e-320, 0, 1.0).is_err());
    }

    #[test]
    fn whole_steps() {
        assert!(is_whole(TS, TS));
        assert!(is_whole(10.0 * TS, TS));
        assert!(is_whole(0.1 - 0.0999, TS));
        assert!(!is_whole(3.7 * TS, TS));
        assert!(!is_whole(0.5 * TS, TS));
    }
}
