//! The study's rows trained for the motions off the training motion (docs/extrapolation.md):
//! identification over the operating envelope the study declares, physics compliance on
//! the envelope's grid, and closed-loop selection over the envelope's identification
//! motions; the least-squares baselines `mass-x` and `friction-x` fitted on the same data,
//! so that every row of a comparison has seen the same motions.

use pgnn_physics::envelope::Envelope;
use pgnn_physics::identification::ExperimentConfig;
use pgnn_physics::trajectory::Preset;
use pgnn_training::compliance::Compliance;

use crate::claims::Claim;
use crate::results::StudyResults;
use pgnn_plant_loop::motion::Motion;

/// How the x rows are identified and trained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extrapolation {
    /// The operating envelope: the identification motions' limits and the compliance grid.
    pub envelope: Envelope,
    /// Identification motions per round, `V / 2^k` with `A / 2^k` (k = 0 .. levels - 1);
    /// 0 keeps the paper's identification (compliance alone, for comparison).
    pub levels: u32,
    /// Rounds of the motions.
    pub rounds: u64,
    /// `gamma_ZE` of the compliance on the envelope's grid.
    pub gamma: Gamma,
    /// `kappa` of the pair penalty on PGNN-II's physics layer (`None`: off).
    pub pair_penalty: Option<f64>,
}

/// How `gamma_ZE` is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gamma {
    /// This value.
    Fixed(f64),
    /// Per configuration, each of [`GAMMAS`] trained, and the one whose selected restart
    /// tracks the envelope's motions best in closed loop (the selection's own score) kept.
    ClosedLoop,
}

/// The `gamma_ZE` values [`Gamma::ClosedLoop`] chooses among: one decade either side of
/// 0.1, where the grid's mean square counts a tenth of the data's (larger values let the
/// grid dominate the first epochs, docs/extrapolation.md).
pub const GAMMAS: [f64; 3] = [0.01, 0.1, 1.0];

impl Gamma {
    /// The values to train with.
    pub fn values(self) -> Vec<f64> {
        match self {
            Gamma::Fixed(g) => vec![g],
            Gamma::ClosedLoop => GAMMAS.to_vec(),
        }
    }
}

impl Extrapolation {
    /// The envelope the study declares for the paper's motor: 0.25 m/s and 20 m/s^2 over
    /// the 0.05 m stroke, a machine rated somewhat above the fastest reference it is tested
    /// on (0.2 m/s, 16 m/s^2), as a machine's limits are above what it runs. A statement
    /// about the machine: none of it is read off the test references' data.
    pub const PAPER_ENVELOPE: Envelope = Envelope {
        velocity: 0.25,
        acceleration: 20.0,
        position: [0.0, 0.05],
    };

    /// The study's settings for the paper's motor: its envelope, four speed levels (0.25
    /// down to 0.03125 m/s), two rounds (1.5 times the paper's samples), `gamma_ZE` chosen
    /// per configuration by the closed-loop score (docs/extrapolation.md, "Measured").
    pub fn paper() -> Self {
        Self::with_envelope(Self::PAPER_ENVELOPE)
    }

    /// The same settings on another envelope.
    pub fn with_envelope(envelope: Envelope) -> Self {
        Self {
            envelope,
            levels: 4,
            rounds: 2,
            gamma: Gamma::ClosedLoop,
            pair_penalty: None,
        }
    }

    /// The envelope identification experiment beside `paper` (its seed, dither, feedback,
    /// sample time, and the jerk of its reference).
    pub fn experiment(&self, paper: &ExperimentConfig) -> ExperimentConfig {
        if self.levels == 0 {
            return paper.clone();
        }
        let jerk = paper
            .custom
            .map_or(Preset::Nominal.limits().jerk, |l| l.jerk);
        ExperimentConfig {
            cycles: self.rounds,
            motions: self.envelope.motions(self.levels, jerk),
            custom: None,
            ..paper.clone()
        }
    }

    /// The compliance the x rows are trained with at `gamma_ZE = gamma`.
    pub fn compliance(&self, gamma: f64) -> Compliance {
        Compliance {
            gamma_data: 0.0,
            gamma_envelope: gamma,
            envelope: self.envelope,
        }
    }

    /// The motions of the closed-loop selection: one back-and-forth of each
    /// identification motion.
    pub fn selection_motions(experiment: &ExperimentConfig) -> Vec<Motion> {
        experiment
            .motions
            .iter()
            .copied()
            .map(Motion::Custom)
            .collect()
    }
}

/// `results` with `mass` and `friction` replaced, per reference, by the better of each and
/// its envelope-data twin (`mass-x`, `friction-x`): beating that one beats both. `None`
/// when the run has no x baselines.
pub fn with_better_baselines(results: &StudyResults) -> Option<StudyResults> {
    let mut v = results.clone();
    for (plain, x) in [("mass", "mass-x"), ("friction", "friction-x")] {
        let (a, b) = (results.mae_um.get(plain)?, results.mae_um.get(x)?);
        v.mae_um.insert(plain.into(), a.better_of(b));
    }
    Some(v)
}

/// The paper's claims with the x rows as "PGNN-I" and "PGNN-II", against both baselines of
/// each kind ([`with_better_baselines`]); empty without x rows.
pub fn claims(results: &StudyResults) -> Vec<Claim> {
    with_better_baselines(results)
        .map(|v| crate::claims::check_kinds(&v, "pgnn1x", "pgnn2x"))
        .unwrap_or_default()
}

/// Whether `name` is one of the x rows (`mass-x`, `friction-x`, `pgnn1x-*`, `pgnn2x-*`).
pub fn is_x(name: &str) -> bool {
    name.ends_with("-x") || name.starts_with("pgnn1x-") || name.starts_with("pgnn2x-")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_experiment_keeps_the_paper_s_seed_and_dither_and_runs_the_envelope_s_motions() {
        let x = Extrapolation::paper();
        let e = x.experiment(&ExperimentConfig::paper(7));
        assert_eq!(e.dither, ExperimentConfig::paper(7).dither);
        assert_eq!(e.cycles, 2);
        let v: Vec<f64> = e.motions.iter().map(|m| m.velocity).collect();
        assert_eq!(v, [0.25, 0.125, 0.0625, 0.03125]);
        // None is a test reference's profile.
        for p in Preset::ALL {
            assert!(e.motions.iter().all(|m| *m != p.limits()), "{p:?}");
        }
        assert!(is_x("friction-x") && is_x("pgnn2x-n2-tanh") && !is_x("pgnn2-n2-tanh"));
    }
}
