//! `report.md`: settings, Tables II and III, the claims, training statistics, timings,
//! deviations from the paper, and the figures.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use pgnn_models::Certificate;
use pgnn_physics::identification::ExperimentConfig;

use crate::claims::Claim;
use crate::models::{BASELINES, label};
use crate::results::StudyResults;
use crate::tables::{table_ii, table_iii};
use crate::training::{SelectionRule, TrainingSummary};

/// Everything the report shows.
#[derive(Debug)]
pub struct ReportInput<'a> {
    /// How the loops were simulated.
    pub evaluator: String,
    /// Restarts per configuration.
    pub restarts: usize,
    /// The identification experiment (its dither seed included).
    pub experiment: &'a ExperimentConfig,
    /// Training seed.
    pub train_seed: u64,
    /// Whether this was the quick run.
    pub quick: bool,
    /// Whether the plant is the paper's motor (compare with the paper, list deviations).
    pub paper_plant: bool,
    /// The closed-loop runs stopped as diverged, one line each.
    pub diverged: &'a [String],
    /// The numbers.
    pub results: &'a StudyResults,
    /// Model order for the tables.
    pub order: &'a [String],
    /// The claims (the paper's reading).
    pub claims: &'a [Claim],
    /// The claims with the best configuration of each kind over both sizes.
    pub claims_any_size: &'a [Claim],
    /// The claims with the x rows in place of the plain PGNNs (empty without them).
    pub claims_extrapolation: &'a [Claim],
    /// The envelope identification of the x rows, in words (`None` without them).
    pub extrapolation: Option<String>,
    /// Per configuration.
    pub training: &'a [TrainingSummary],
    /// (part, seconds).
    pub timings: &'a [(String, f64)],
    /// Figure file names with captions.
    pub figures: &'a [(String, String)],
    /// Every model's stability certificate (after Bolderman et al. 2023).
    pub certificates: &'a BTreeMap<String, Certificate>,
}

/// The Markdown text.
pub fn render(r: &ReportInput<'_>) -> String {
    let mut s = String::new();
    if r.paper_plant {
        let _ = writeln!(
            s,
            "# Reproduction of Bolderman, Lazar, Butler (CCTA 2021)\n"
        );
        let _ = writeln!(
            s,
            "Physics-guided neural networks for inversion-based feedforward of a coreless linear motor, \
             reproduced through the FMUs `ClmPlant` and `PgnnController`.\n"
        );
    } else {
        let _ = writeln!(
            s,
            "# The study of Bolderman, Lazar, Butler (CCTA 2021) on another plant\n"
        );
        let _ = writeln!(
            s,
            "Physics-guided neural networks for inversion-based feedforward, identified, trained and evaluated on \
             the plant of the simulation below with the paper's method and settings. Its true parameters are \
             unknown to the study, so there is no ideal feedforward; the paper's numbers are for another motor.\n"
        );
    }
    let _ = writeln!(s, "## Settings\n");
    let _ = writeln!(s, "- Simulation: {}, Ts = 1e-4 s.", r.evaluator);
    let _ = writeln!(
        s,
        "- Feedback: the PID of eq:Feedback in series form, gain {} N/m, bandwidth {} Hz.",
        r.experiment.feedback.gain, r.experiment.feedback.bandwidth
    );
    let _ = writeln!(
        s,
        "- Identification: {}, seed {}.",
        r.experiment.describe(),
        r.experiment.dither.seed
    );
    let _ = writeln!(s, "- Data split: 70/15/15 in contiguous blocks.");
    let _ = writeln!(
        s,
        "- Training: trainlm (mu 1e-3, mu_dec 0.1, mu_inc 10, mu_max 1e10, 1000 epochs, min_grad 1e-7, max_fail 6), \
         {} restarts per configuration (seed {}){}; the guard rejects candidates with an unbounded recursion or a net \
         standstill force above the largest holding force seen in the data; of the others, the one with the lowest \
         closed-loop tracking MAE on the identification reference (nominal, no dither) is selected (beyond the paper, \
         which selects by validation MSE; both rules are compared below).",
        r.restarts,
        r.train_seed,
        if r.quick { ", quick run" } else { "" }
    );
    let _ = writeln!(
        s,
        "- Evaluation: one back-and-forth motion of each reference, no dither; MAE = mean |e|.\n"
    );
    let _ = writeln!(
        s,
        "## Table II: one-step test MSE\n\n{}",
        table_ii(r.results, r.order)
    );
    if r.paper_plant {
        let _ = writeln!(s, "The paper reports 8.22e3 N^2 without feedforward.\n");
    }
    let _ = writeln!(
        s,
        "## Table III: tracking MAE\n\nBest per reference in **bold**, second best in _italic_.\n\n{}",
        table_iii(r.results, r.order)
    );
    if !r.diverged.is_empty() {
        let _ = writeln!(
            s,
            "Runs stopped as diverged (MAE \"diverged\" above, `null` in results.json):\n"
        );
        for d in r.diverged {
            let _ = writeln!(s, "- {d}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## The paper's claims\n");
    let _ = writeln!(
        s,
        "\"PGNN-I\", \"PGNN-II\" and \"NNARX\" as the paper takes them: n = 2 (\"n = 2 yields better tracking \
         performance\"), the activation chosen by tracking on the nominal reference.\n"
    );
    let line = |s: &mut String, c: &Claim| {
        let _ = writeln!(
            s,
            "- {} **{}**: {}. {}",
            if c.holds { "[x]" } else { "[ ]" },
            if c.holds { "holds" } else { "does not hold" },
            c.statement,
            c.detail
        );
    };
    for c in r.claims {
        line(&mut s, c);
    }
    let _ = writeln!(
        s,
        "\nA stricter reading, the best nominal configuration of each kind over both sizes (n = 2 and 4):\n"
    );
    for c in r.claims_any_size {
        line(&mut s, c);
    }
    let _ = writeln!(
        s,
        "\nWhere a claim fails in the stricter reading, it is because an n = 4 network that tracks best on the nominal \
         reference (the training reference) extrapolates worse to the fast one, whose velocities are four times those \
         of the training data: the paper's own observation that n = 4 overfits.\n"
    );
    if !r.claims_extrapolation.is_empty() {
        let _ = writeln!(
            s,
            "\n### Off the training motion: the x rows\n\nThe same claims with the envelope PGNNs (`pgnn1x-*`, \
             `pgnn2x-*`: {}, physics compliance on the envelope's grid, closed-loop selection over the envelope's \
             motions; docs/extrapolation.md) in place of the plain ones, against both mass-acceleration \
             feedforwards and both friction compensators (the paper's data's and the envelope data's; in the \
             numbers below, \"mass\" and \"friction\" are per reference the better of the two):\n",
            r.extrapolation
                .as_deref()
                .unwrap_or("envelope identification")
        );
        for c in r.claims_extrapolation {
            line(&mut s, c);
        }
        gamma_choices(&mut s, r.results);
    }
    selection_rules(&mut s, r.results);
    certificates(&mut s, r.certificates, r.order);
    beyond_the_paper(&mut s, r.results);
    let _ = writeln!(
        s,
        "## Training\n\n| configuration | restarts | epochs | best validation MSE | median validation MSE | selected test MSE | guard rejected | guard changed selection |\n|---|---:|---:|---:|---:|---:|---:|---|"
    );
    for t in r.training {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.4} | {:.4} | {:.4} | {} | {} |",
            t.name,
            t.restarts,
            t.epochs,
            t.best_validation,
            t.median_validation,
            t.selected_test,
            t.rejected,
            if t.guard_changed { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        s,
        "\n## Timings\n\nOn {} threads of {}.\n\n| part | wall time [s] |\n|---|---:|",
        rayon::current_num_threads(),
        pgnn_training::kernel::describe()
    );
    for (part, secs) in r.timings {
        let _ = writeln!(s, "| {part} | {secs:.2} |");
    }
    let _ = writeln!(s, "\n## Figures\n");
    for (file, caption) in r.figures {
        let _ = writeln!(s, "![{caption}]({file})\n\n{caption}\n");
    }
    let _ = writeln!(s, "## Deviations from the paper\n");
    if r.paper_plant {
        let _ = writeln!(
            s,
            "- The feedback controller as printed in the paper is unstable on the motor; the series form with the same \
             corner frequencies is used (5 Hz crossover, 38 degrees phase margin).\n\
             - The force ripple of the paper's Simulink model is unpublished; the plant has a 0.05 N ripple at a 0.03 m pitch."
        );
    } else {
        let _ = writeln!(
            s,
            "- The plant is not the paper's motor; the feedback is the series form of eq:Feedback (the printed one is \
             unstable on the paper's motor) with the gain and bandwidth above."
        );
    }
    let _ = writeln!(
        s,
        "- MATLAB's random data division is replaced by contiguous blocks; Nguyen-Widrow initialization as MATLAB's initnw.\n\
         - Selection adds a guard, and selects by closed-loop tracking on the identification reference instead of \
           validation MSE (see Selection rules).\n\
         - The tables of the paper are images not included in its source, so only its stated relations are compared."
    );
    s
}

/// The table of what each selection rule chose and how its choice tracks.
fn selection_rules(s: &mut String, results: &StudyResults) {
    if results.selection.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "## Selection rules\n\n\
         Per configuration, the restart each rule selects among the candidates passing the guard, and how that model \
         then tracks. The closed-loop rule runs each candidate in closed loop on the identification reference (nominal, \
         no dither; for the x rows each of the envelope's motions, scored by the mean MAE) and keeps the lowest MAE; it \
         never sees the fast and slow references. The tables above show the rule marked in force.\n\n\
         | configuration | rule | restart | test MSE [N^2] | nominal [um] | fast [um] | slow [um] |\n\
         |---|---|---:|---:|---:|---:|---:|"
    );
    for (name, sel) in &results.selection {
        let rows = [
            (SelectionRule::Validation, Some(sel.by_validation)),
            (SelectionRule::ClosedLoop, sel.by_closed_loop),
        ];
        for (rule, choice) in rows {
            let Some(c) = choice else { continue };
            let in_force = match sel.by_closed_loop {
                Some(_) => rule == sel.rule,
                None => rule == SelectionRule::Validation,
            };
            let mark = match (in_force, sel.by_closed_loop) {
                (true, None) if sel.rule == SelectionRule::ClosedLoop => {
                    " (in force: no guard-passing candidate ran)"
                }
                (true, _) => " (in force)",
                (false, _) => "",
            };
            let _ = writeln!(
                s,
                "| {} | {}{mark} | {} | {:.4} | {} | {} | {} |",
                label(name),
                rule.describe(),
                c.restart,
                c.test_mse_n2,
                um(c.mae_um.nominal),
                um(c.mae_um.fast),
                um(c.mae_um.slow)
            );
        }
    }
    let _ = writeln!(s);
}

fn um(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3}")
    } else {
        "diverged".into()
    }
}

/// How many learned models are certified, and every model's bound.
fn certificates(s: &mut String, certificates: &BTreeMap<String, Certificate>, order: &[String]) {
    let learned: Vec<&String> = order
        .iter()
        .filter(|n| certificates.contains_key(*n) && !BASELINES.contains(&n.as_str()))
        .collect();
    let certified = learned
        .iter()
        .filter(|n| certificates[**n].certified)
        .count();
    let _ = writeln!(
        s,
        "## Stability certificates of the recursion

\
         Every feedforward runs on its own output, u(t) = g(u(t-1), r). A Lipschitz constant L < 1 of g in u(t-1) \
         (a sufficient bound from the weights, after Bolderman et al. 2023) makes the recursion a contraction, hence input-to-state \
         stable; L >= 1 proves nothing either way. The paper's form has -u(t-1) (L = 1 for mass, friction and ideal: \
         marginally stable). **{certified} of the {} selected networks are certified.**\n\n\
         | model | L in u(t-1) | certified |\n|---|---:|---|",
        learned.len()
    );
    for n in order {
        if let Some(c) = certificates.get(n) {
            let _ = writeln!(
                s,
                "| {} | {:.4} | {} |",
                label(n),
                c.lipschitz_u_prev,
                if c.certified { "yes" } else { "no" }
            );
        }
    }
    let _ = writeln!(s);
}

/// The extended study's parameter drift and the L-curves' choices.
fn beyond_the_paper(s: &mut String, results: &StudyResults) {
    if let Some(d) = &results.drift {
        let _ = writeln!(
            s,
            "## Parameter drift of PGNN-II's physics layer

\
             Each PGNN-II's physics-layer mass and friction in physical units, beside the plant's and the least-squares \
             ones (the plant's true values are what no real motor offers).\n\n{}",
            d.markdown()
        );
    }
    if !results.lcurves.is_empty() {
        let _ = writeln!(
            s,
            "## Regularized PGNN-II: lambda by the L-curve\n\n\
             | configuration | chosen lambda | its training MSE [N^2] | its regularization term [N^2] |\n|---|---:|---:|---:|"
        );
        for (name, c) in &results.lcurves {
            let p = &c.points[c.chosen];
            let _ = writeln!(
                s,
                "| {} | {:.3e} | {:.4} | {:.4} |",
                label(name),
                p.lambda,
                p.data_fit,
                p.penalty
            );
        }
        let _ = writeln!(s);
    }
}

/// The x rows' `gamma_ZE`: the value trained with, and with several values the selected
/// restart's closed-loop score over the envelope's motions at each.
fn gamma_choices(s: &mut String, results: &StudyResults) {
    if results.gamma.is_empty() {
        return;
    }
    let gammas = &results.gamma.values().next().expect("not empty").gammas;
    let _ = write!(
        s,
        "\nPhysics compliance of the x rows, `gamma_ZE`{}:\n\n| configuration | gamma_ZE |",
        if gammas.len() > 1 {
            " (the value whose selected restart tracks the envelope's motions best; score = mean MAE over them)"
        } else {
            ""
        }
    );
    for g in gammas.iter().filter(|_| gammas.len() > 1) {
        let _ = write!(s, " score at {g} [um] |");
    }
    let _ = write!(s, "\n|---|---:|");
    for _ in gammas.iter().filter(|_| gammas.len() > 1) {
        let _ = write!(s, "---:|");
    }
    let _ = writeln!(s);
    for (name, c) in &results.gamma {
        let _ = write!(s, "| {} | {} |", label(name), c.chosen);
        for score in c.scores_um.iter().filter(|_| gammas.len() > 1) {
            match score {
                Some(x) => {
                    let _ = write!(s, " {x:.3} |");
                }
                None => {
                    let _ = write!(s, " - |");
                }
            }
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s);
}
