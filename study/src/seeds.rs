//! Robustness over seeds: the study repeated for `K` pairs of identification
//! (dither) and training (initial weights) seeds, and per claim and per method on how many
//! pairs it holds, with the spread of the MAEs. One seed pair shows one draw; the paper's
//! claims are about methods, which only many draws can show.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use crate::claims;
use crate::models::label;
use crate::results::StudyResults;
use crate::tables::PRESETS;

/// One pair of seeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SeedPair {
    /// Dither seed of the identification experiment.
    pub identification: u64,
    /// Seed of the networks' initial weights.
    pub training: u64,
}

impl SeedPair {
    /// The `count` pairs from `first`: `(first.identification + i, first.training + i)`,
    /// so the first pair is the single study's.
    pub fn sequence(first: SeedPair, count: usize) -> Vec<SeedPair> {
        (0..count as u64)
            .map(|i| SeedPair {
                identification: first.identification + i,
                training: first.training + i,
            })
            .collect()
    }

    /// The pair's output folder name, `seeds-<identification>-<training>`.
    pub fn folder(&self) -> String {
        format!("seeds-{}-{}", self.identification, self.training)
    }
}

/// A way of reading the study's results for the claims: which selection rule and which
/// PGNN-II training the claims' "PGNN-I" and "PGNN-II" stand for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimMethod {
    /// The paper's: validation-MSE selection (with the guard), plain PGNNs.
    Validation,
    /// Closed-loop selection, plain PGNNs (the study's tables).
    ClosedLoop,
    /// Closed-loop selection, regularized PGNN-II (`pgnn2r-*`).
    Regularized,
    /// Closed-loop selection, orthogonal-projection PGNN-II (`pgnn2o-*`).
    Orthogonal,
    /// Closed-loop selection, PGNN-I and PGNN-II trained with the stability certificate
    /// imposed (`pgnn1c-*`, `pgnn2c-*`).
    Certified,
    /// The x rows (`pgnn1x-*`, `pgnn2x-*`: envelope identification, physics compliance),
    /// checked against both mass-acceleration and both friction compensators (the paper's
    /// and the envelope data's): per reference the better of each pair stands in for it.
    Extrapolation,
}

impl ClaimMethod {
    /// All methods, the paper's first.
    pub const ALL: [ClaimMethod; 6] = [
        ClaimMethod::Validation,
        ClaimMethod::ClosedLoop,
        ClaimMethod::Regularized,
        ClaimMethod::Orthogonal,
        ClaimMethod::Certified,
        ClaimMethod::Extrapolation,
    ];

    /// For tables.
    pub fn describe(self) -> &'static str {
        match self {
            ClaimMethod::Validation => "validation selection (paper)",
            ClaimMethod::ClosedLoop => "closed-loop selection",
            ClaimMethod::Regularized => "closed-loop, regularized PGNN-II",
            ClaimMethod::Orthogonal => "closed-loop, orthogonal PGNN-II",
            ClaimMethod::Certified => "closed-loop, certified PGNN-I and PGNN-II",
            ClaimMethod::Extrapolation => "envelope PGNN-I and PGNN-II (x rows)",
        }
    }

    /// The configurations' name prefixes that stand in for the plain kinds, with the
    /// kind each replaces (none for the selection rules).
    fn stand_ins(self) -> &'static [(&'static str, &'static str)] {
        match self {
            ClaimMethod::Validation | ClaimMethod::ClosedLoop => &[],
            ClaimMethod::Regularized => &[("pgnn2r-", "pgnn2")],
            ClaimMethod::Orthogonal => &[("pgnn2o-", "pgnn2")],
            ClaimMethod::Certified => &[("pgnn1c-", "pgnn1"), ("pgnn2c-", "pgnn2")],
            ClaimMethod::Extrapolation => &[("pgnn1x-", "pgnn1"), ("pgnn2x-", "pgnn2")],
        }
    }

    /// `results` as this method reads them (`None` when the run lacks the method's
    /// models): the validation rule's numbers in place of the tables' for every
    /// configuration, or the `pgnn2r-*`/`pgnn2o-*` configurations in place of `pgnn2-*`,
    /// or `pgnn1c-*`/`pgnn2c-*` in place of `pgnn1-*`/`pgnn2-*`.
    pub fn view(self, results: &StudyResults) -> Option<StudyResults> {
        let mut v = results.clone();
        match self {
            ClaimMethod::ClosedLoop => {}
            ClaimMethod::Validation => {
                if results.selection.is_empty() {
                    return None;
                }
                for (name, sel) in &results.selection {
                    v.mae_um.insert(name.clone(), sel.by_validation.mae_um);
                    v.mse_n2.insert(name.clone(), sel.by_validation.test_mse_n2);
                }
            }
            ClaimMethod::Regularized
            | ClaimMethod::Orthogonal
            | ClaimMethod::Certified
            | ClaimMethod::Extrapolation => {
                for &(prefix, kind) in self.stand_ins() {
                    let replacing: Vec<(String, String)> = results
                        .mae_um
                        .keys()
                        .filter_map(|n| n.strip_prefix(prefix).map(|r| (n.clone(), r.to_owned())))
                        .collect();
                    if replacing.is_empty() {
                        return None;
                    }
                    // Only the method's networks of this kind remain, under the plain
                    // names.
                    let keep = |n: &String| !n.starts_with(kind);
                    v.mae_um.retain(|n, _| keep(n));
                    v.mse_n2.retain(|n, _| keep(n));
                    v.selection.retain(|n, _| keep(n));
                    for (from, rest) in replacing {
                        let to = format!("{kind}-{rest}");
                        v.mae_um.insert(to.clone(), results.mae_um[&from]);
                        if let Some(m) = results.mse_n2.get(&from) {
                            v.mse_n2.insert(to, *m);
                        }
                    }
                }
                if self == ClaimMethod::Extrapolation {
                    // Against both baselines of each kind: per reference the better one.
                    let b = crate::extrapolation::with_better_baselines(results)?;
                    for name in ["mass", "friction"] {
                        v.mae_um.insert(name.into(), b.mae_um[name]);
                    }
                }
            }
        }
        Some(v)
    }
}

/// Min, median and max over seed pairs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Smallest.
    pub min: f64,
    /// Median (the lower middle of an even count).
    pub median: f64,
    /// Largest.
    pub max: f64,
}

impl Spread {
    /// Of `values` (not empty); non-finite values (diverged runs) sort last.
    pub fn of(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        Self {
            min: values[0],
            median: values[(values.len() - 1) / 2],
            max: values[values.len() - 1],
        }
    }
}

/// On how many seed pairs one claim holds under one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimCount {
    /// The claim.
    pub statement: String,
    /// The method.
    pub method: ClaimMethod,
    /// Seed pairs on which it holds.
    pub holds: usize,
    /// Seed pairs the method could be read on.
    pub of: usize,
}

/// The robustness summary, `seeds.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Robustness {
    /// The seed pairs, in run order.
    pub seeds: Vec<SeedPair>,
    /// Per claim and method.
    pub claims: Vec<ClaimCount>,
    /// Per method, on how many pairs all four claims hold.
    pub all_claims: BTreeMap<String, (usize, usize)>,
    /// Per model and reference, the MAE spread \[um\].
    pub mae_um: BTreeMap<String, BTreeMap<String, Spread>>,
}

/// The summary of the studies `runs` (one per pair of `seeds`).
pub fn robustness(seeds: &[SeedPair], runs: &[StudyResults]) -> Robustness {
    let mut claims_out: Vec<ClaimCount> = Vec::new();
    let mut all_claims = BTreeMap::new();
    for method in ClaimMethod::ALL {
        let per_run: Vec<Vec<claims::Claim>> = runs
            .iter()
            .filter_map(|r| method.view(r))
            .map(|v| claims::check(&v))
            .filter(|c| !c.is_empty())
            .collect();
        if per_run.is_empty() {
            continue;
        }
        for (i, c) in per_run[0].iter().enumerate() {
            claims_out.push(ClaimCount {
                statement: c.statement.clone(),
                method,
                holds: per_run.iter().filter(|cs| cs[i].holds).count(),
                of: per_run.len(),
            });
        }
        let all = per_run
            .iter()
            .filter(|cs| cs.iter().all(|c| c.holds))
            .count();
        all_claims.insert(method.describe().to_owned(), (all, per_run.len()));
    }
    let mut mae_um: BTreeMap<String, BTreeMap<String, Spread>> = BTreeMap::new();
    if let Some(first) = runs.first() {
        for name in first.mae_um.keys() {
            let mut per = BTreeMap::new();
            for p in PRESETS {
                let v: Vec<f64> = runs
                    .iter()
                    .filter_map(|r| r.mae_um.get(name).map(|m| m.get(p)))
                    .collect();
                if !v.is_empty() {
                    per.insert(p.to_owned(), Spread::of(v));
                }
            }
            mae_um.insert(name.clone(), per);
        }
    }
    Robustness {
        seeds: seeds.to_vec(),
        claims: claims_out,
        all_claims,
        mae_um,
    }
}

/// `seeds.md`: the claims per method as "holds on k of K", then the MAE spreads of the
/// models in `order`.
pub fn render(r: &Robustness, order: &[String]) -> String {
    let mut s = String::new();
    let pairs: Vec<String> = r
        .seeds
        .iter()
        .map(|p| format!("({}, {})", p.identification, p.training))
        .collect();
    let _ = writeln!(
        s,
        "# Robustness over seeds\n\n{} pairs of (identification dither seed, training seed): {}.\n",
        r.seeds.len(),
        pairs.join(", ")
    );
    let methods: Vec<ClaimMethod> = ClaimMethod::ALL
        .into_iter()
        .filter(|m| r.claims.iter().any(|c| c.method == *m))
        .collect();
    let _ = writeln!(
        s,
        "## The paper's claims: on how many seed pairs each holds\n\n| claim | {} |\n|---|{}",
        methods
            .iter()
            .map(|m| m.describe())
            .collect::<Vec<_>>()
            .join(" | "),
        "---:|".repeat(methods.len())
    );
    let statements: Vec<&String> = {
        let mut v: Vec<&String> = Vec::new();
        for c in &r.claims {
            if !v.contains(&&c.statement) {
                v.push(&c.statement);
            }
        }
        v
    };
    for st in statements {
        let cells: Vec<String> = methods
            .iter()
            .map(|m| {
                r.claims
                    .iter()
                    .find(|c| c.method == *m && &c.statement == st)
                    .map_or("-".into(), |c| format!("{} of {}", c.holds, c.of))
            })
            .collect();
        let _ = writeln!(s, "| {st} | {} |", cells.join(" | "));
    }
    let all: Vec<String> = methods
        .iter()
        .map(|m| {
            r.all_claims
                .get(m.describe())
                .map_or("-".into(), |(k, n)| format!("**{k} of {n}**"))
        })
        .collect();
    let _ = writeln!(s, "| all four | {} |\n", all.join(" | "));
    let _ = writeln!(
        s,
        "## Tracking MAE over seed pairs [um]: min / median / max\n\n| model | nominal | fast | slow |\n|---|---:|---:|---:|"
    );
    for name in order {
        let Some(per) = r.mae_um.get(name) else {
            continue;
        };
        let cell = |p: &str| {
            per.get(p).map_or("-".into(), |x| {
                format!("{} / {} / {}", num(x.min), num(x.median), num(x.max))
            })
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            label(name),
            cell("nominal"),
            cell("fast"),
            cell("slow")
        );
    }
    s
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3}")
    } else {
        "diverged".into()
    }
}

/// Runs the study `config` once per pair of `seeds`, each into `config.out/<pair folder>`,
/// and writes `seeds.md` and `seeds.json` to `config.out`.
pub fn run_seeds(
    config: &crate::StudyConfig,
    seeds: &[SeedPair],
    progress: &dyn crate::Progress,
) -> Result<(Robustness, Vec<crate::StudyOutcome>), crate::StudyError> {
    let mut outcomes = Vec::new();
    for pair in seeds {
        let mut one = config.clone();
        one.experiment.dither.seed = pair.identification;
        one.train_seed = pair.training;
        one.out = config.out.join(pair.folder());
        outcomes.push(crate::run(&one, progress)?);
    }
    let results: Vec<StudyResults> = outcomes.iter().map(|o| o.results.clone()).collect();
    let summary = robustness(seeds, &results);
    let order = outcomes
        .first()
        .map(|o| o.order.clone())
        .unwrap_or_default();
    let write = |name: &str, text: String| {
        let path = config.out.join(name);
        std::fs::write(&path, text).map_err(crate::StudyError::file(&path))
    };
    write("seeds.md", render(&summary, &order))?;
    write(
        "seeds.json",
        serde_json::to_string_pretty(&summary).expect("numbers and names serialize"),
    )?;
    Ok((summary, outcomes))
}
