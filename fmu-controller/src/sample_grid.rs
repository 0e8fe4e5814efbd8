//! Where a communication step falls on the controller's sample grid `t_k = t_0 + k*ts`
//! (`t_0` the first communication point).
//!
//! A communication step `[t, t + h)` runs every sample instant inside it; an instant at the
//! step's end belongs to the next step. The position of the current communication point is
//! kept relative to the grid: the first instant not yet run, `k`, and the point's offset
//! from it in samples, in `(-1, 0]` (0: at instant `k`; -0.3: 0.3 samples before it). A
//! step moves the point by `h/ts`, and an end within [`TOLERANCE`] samples of an instant is
//! put exactly at it. So importers' rounding cannot move a sample from one step to another:
//! neither fmpy's points `start + n*h` (whose steps differ from `h` in the last bits) nor a
//! master that adds up `t += h` (whose points are 2e-5 samples off the grid after 10^6
//! steps of 1e-4 s), and whole-sample steps stay exactly on the grid however long the run.

/// How close, in samples (a tolerance relative to `ts`), the end of a step must be to a
/// sample instant to be at it. Far above the rounding of a master's `h/ts` (for ts = 1e-4 s,
/// 2e-11 samples at t = 10 s, 1e-9 at t = 1000 s) and far below any step a master means.
pub const TOLERANCE: f64 = 1e-6;

/// The most samples one communication step may run: 1e8 (10^4 s of simulated time at the
/// default ts = 1e-4 s, seconds of computing). A longer step is refused instead of keeping
/// the importer waiting for minutes or hours (a step of 1e6 s would be 1e10 samples).
pub const MAX_SAMPLES_PER_STEP: u64 = 100_000_000;

/// The samples a communication step runs, and where it ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSamples {
    /// How many samples, from the first one not yet run.
    pub count: u64,
    /// The step's end relative to the first instant not run after it, in samples, in
    /// `(-1, 0]`; exactly 0 when it ends at that instant.
    pub offset: f64,
}

impl StepSamples {
    /// The step ends at a sample instant (which belongs to the next step).
    pub fn ends_at_instant(&self) -> bool {
        self.offset == 0.0
    }
}

/// A step that would run more than [`MAX_SAMPLES_PER_STEP`] samples (or a number that is
/// not one: a `ts` so small that `h/ts` is not finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TooManySamples(pub f64);

/// The samples of a step of `h` from a point `offset` samples (in `(-1, 0]`) from the first
/// instant not yet run.
pub fn step_samples(offset: f64, h: f64, ts: f64) -> Result<StepSamples, TooManySamples> {
    let mut end = offset + h / ts;
    let nearest = end.round();
    if (end - nearest).abs() <= TOLERANCE {
        end = nearest;
    }
    // The instants in [offset, end): 0, 1, .., ceil(end) - 1.
    let count = end.ceil();
    if !(count <= MAX_SAMPLES_PER_STEP as f64) {
        return Err(TooManySamples(count));
    }
    let count = count.max(0.0);
    Ok(StepSamples {
        count: count as u64,
        // `+ 0.0` turns the -0.0 of a step ending just at an instant into 0.
        offset: end - count + 0.0,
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

    fn step(offset: f64, h: f64) -> (u64, f64) {
        let s = step_samples(offset, h, TS).unwrap();
        (s.count, s.offset)
    }

    fn close(a: (u64, f64), b: (u64, f64)) -> bool {
        a.0 == b.0 && (a.1 - b.1).abs() < 1e-9
    }

    #[test]
    fn an_instant_at_the_end_of_a_step_belongs_to_the_next_step() {
        assert_eq!(step(0.0, TS), (1, 0.0));
        assert_eq!(step(0.0, 10.0 * TS), (10, 0.0));
        // Steps a few ulps either side of whole samples, as fmpy's `(n+1)*h - n*h` are.
        for n in [1_i64, 7, 39_340, 10_000_000] {
            let (t, next) = (n as f64 * TS, (n + 1) as f64 * TS);
            for end in [next.next_down(), next, next.next_up()] {
                assert_eq!(step(0.0, end - t), (1, 0.0), "n = {n}, end = {end:e}");
            }
        }
    }

    #[test]
    fn a_master_adding_up_its_time_stays_on_the_grid() {
        // After 10^6 steps of t += 1e-4 the point is 2e-5 samples off n*ts; every step is
        // still one sample ending at an instant.
        let mut t = 0.0_f64;
        for n in 0..1_000_000 {
            let next = t + TS;
            assert_eq!(step(0.0, next - t), (1, 0.0), "step {n} at t = {t}");
            t = next;
        }
        assert!((t / TS - 1e6).abs() > 1e-5, "the sum did drift: {t}");
    }

    #[test]
    fn a_step_of_a_fraction_runs_the_instants_inside_it() {
        // [0, 3.7 ts): instants 0, 1, 2, 3; [3.7, 7.4): 4, 5, 6, 7; [7.4, 11.1): 8 .. 11.
        let (n, off) = step(0.0, 3.7 * TS);
        assert!(close((n, off), (4, -0.3)), "{n} {off}");
        let (n, off) = step(off, 3.7 * TS);
        assert!(close((n, off), (4, -0.6)), "{n} {off}");
        let (n, off) = step(off, 3.7 * TS);
        assert!(close((n, off), (4, -0.9)), "{n} {off}");
        // Ten steps of 3.7 end exactly at instant 37.
        let (mut count, mut off) = (0, 0.0);
        for _ in 0..10 {
            let s = step_samples(off, 3.7 * TS, TS).unwrap();
            count += s.count;
            off = s.offset;
        }
        assert_eq!((count, off), (37, 0.0));
        // [0.5, 1): none; [1, 1.5): instant 1; [1.5, 3): instant 2.
        assert_eq!(step(-0.5, 0.5 * TS), (0, 0.0));
        assert!(close(step(0.0, 0.5 * TS), (1, -0.5)));
        assert_eq!(step(-0.5, 1.5 * TS), (1, 0.0));
        // Within the tolerance of an instant counts as at it; beyond it, past it or before.
        assert_eq!(step(0.0, (1.0 + 0.5 * TOLERANCE) * TS), (1, 0.0));
        assert_eq!(step(0.0, (1.0 + 2.0 * TOLERANCE) * TS).0, 2);
        assert_eq!(step(0.0, (1.0 - 2.0 * TOLERANCE) * TS).0, 1);
        // A step far shorter than the tolerance stays at the instant, and runs nothing.
        assert_eq!(step(0.0, 1e-3 * TOLERANCE * TS), (0, 0.0));
    }

    #[test]
    fn steps_beyond_the_bound_or_with_a_vanishing_ts_are_refused() {
        let max = MAX_SAMPLES_PER_STEP as f64;
        assert_eq!(step(0.0, max * TS), (MAX_SAMPLES_PER_STEP, 0.0));
        assert_eq!(
            step_samples(0.0, 1e6, TS),
            Err(TooManySamples((1e6 / TS).round()))
        );
        assert!(step_samples(0.0, (max + 1.0) * TS, TS).is_err());
        assert!(step_samples(0.0, 1.0, 0.0).is_err());
        assert!(step_samples(0.0, 1.0, 1e-320).is_err());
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
