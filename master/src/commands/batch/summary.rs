//! `--summary VARIABLE:REDUCTION,...`: each run reduced to numbers while it goes (an
//! observer beside the CSV, so `--no-traces` needs no trace), kept per set in
//! `summaries/<name>.json` and merged into `summary.csv`.

use pgnn_cosim::observer::{Observer, SystemView};
use pgnn_cosim::system::VarRef;
use pgnn_cosim::{Error, Value};
use serde::{Deserialize, Serialize};

/// What one number of a summary is, over every communication point of the run (the start
/// point included, decimation ignored).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduction {
    /// The value at the stop time.
    Final,
    Mean,
    Min,
    Max,
    /// Largest |x|.
    MaxAbs,
    /// Mean |x|.
    Mae,
    /// sqrt(mean x^2).
    Rms,
}

impl Reduction {
    const ALL: [(&'static str, Reduction); 7] = [
        ("final", Reduction::Final),
        ("mean", Reduction::Mean),
        ("min", Reduction::Min),
        ("max", Reduction::Max),
        ("maxabs", Reduction::MaxAbs),
        ("mae", Reduction::Mae),
        ("rms", Reduction::Rms),
    ];

    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, r)| *r == self)
            .map_or("?", |(n, _)| n)
    }
}

/// One `--summary`: a variable and its reductions.
#[derive(Debug, Clone, PartialEq)]
pub struct SummarySpec {
    pub variable: String,
    pub reductions: Vec<Reduction>,
}

impl std::str::FromStr for SummarySpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let known = || {
            Reduction::ALL
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (variable, list) = s.rsplit_once(':').ok_or_else(|| {
            format!(
                "`{s}` is not VARIABLE:REDUCTION[,REDUCTION...] (reductions: {})",
                known()
            )
        })?;
        let variable = variable.trim();
        if variable.is_empty() {
            return Err(format!("`{s}` names no variable"));
        }
        let reductions = list
            .split(',')
            .map(|r| {
                let r = r.trim();
                Reduction::ALL
                    .iter()
                    .find(|(n, _)| *n == r)
                    .map(|(_, red)| *red)
                    .ok_or_else(|| format!("unknown reduction `{r}` in `{s}` (known: {})", known()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SummarySpec {
            variable: variable.to_owned(),
            reductions,
        })
    }
}

impl std::fmt::Display for SummarySpec {
    /// As the command line spells it: `variable:reduction,reduction`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> = self.reductions.iter().map(|r| r.name()).collect();
        write!(f, "{}:{}", self.variable, names.join(","))
    }
}

impl Serialize for SummarySpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for SummarySpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(serde::de::Error::custom)
    }
}

/// The running sums of one variable.
#[derive(Debug, Clone, Copy)]
struct Accumulator {
    n: u64,
    sum: f64,
    sum_abs: f64,
    sum_sq: f64,
    min: f64,
    max: f64,
    max_abs: f64,
    last: f64,
}

impl Default for Accumulator {
    fn default() -> Self {
        Accumulator {
            n: 0,
            sum: 0.0,
            sum_abs: 0.0,
            sum_sq: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            max_abs: 0.0,
            last: f64::NAN,
        }
    }
}

impl Accumulator {
    fn add(&mut self, x: f64) {
        self.n += 1;
        self.sum += x;
        self.sum_abs += x.abs();
        self.sum_sq += x * x;
        // NaN propagates into min and max (f64::min would drop it).
        self.min = if x < self.min || x.is_nan() {
            x
        } else {
            self.min
        };
        self.max = if x > self.max || x.is_nan() {
            x
        } else {
            self.max
        };
        self.max_abs = if x.abs() > self.max_abs || x.is_nan() {
            x.abs()
        } else {
            self.max_abs
        };
        self.last = x;
    }

    fn value(&self, r: Reduction) -> f64 {
        if self.n == 0 {
            return f64::NAN;
        }
        let n = self.n as f64;
        match r {
            Reduction::Final => self.last,
            Reduction::Mean => self.sum / n,
            Reduction::Min => self.min,
            Reduction::Max => self.max,
            Reduction::MaxAbs => self.max_abs,
            Reduction::Mae => self.sum_abs / n,
            Reduction::Rms => (self.sum_sq / n).sqrt(),
        }
    }
}

/// Reduces the `--summary` variables at every communication point.
#[derive(Debug)]
pub struct SummaryObserver {
    specs: Vec<SummarySpec>,
    /// Prepended to the names to resolve them (`<instance>.` for a single FMU, whose
    /// variables the user names bare).
    prefix: String,
    /// Resolved at the first point (the system is loaded by then).
    vars: Option<Vec<VarRef>>,
    sums: Vec<Accumulator>,
}

impl SummaryObserver {
    pub fn new(specs: Vec<SummarySpec>, prefix: String) -> Self {
        let sums = vec![Accumulator::default(); specs.len()];
        SummaryObserver {
            specs,
            prefix,
            vars: None,
            sums,
        }
    }

    /// `variable:reduction` and its value as the shortest text that reads back the same
    /// number, in the order of the specs.
    pub fn results(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for (spec, sums) in self.specs.iter().zip(&self.sums) {
            for &r in &spec.reductions {
                out.push((column_name(spec, r), format!("{:?}", sums.value(r))));
            }
        }
        out
    }
}

/// The `summary.csv` column of one reduction.
pub fn column_name(spec: &SummarySpec, r: Reduction) -> String {
    format!("{}:{}", spec.variable, r.name())
}

impl Observer for SummaryObserver {
    fn observe(&mut self, system: &mut SystemView<'_>) -> pgnn_cosim::Result<()> {
        if self.vars.is_none() {
            let vars = self
                .specs
                .iter()
                .map(|s| system.resolve(&format!("{}{}", self.prefix, s.variable)))
                .collect::<pgnn_cosim::Result<Vec<_>>>()?;
            self.vars = Some(vars);
        }
        let vars = self.vars.as_deref().unwrap_or_default();
        for (var, sums) in vars.iter().zip(&mut self.sums) {
            let x = match system.get(var)? {
                Value::Real(x) => x,
                Value::Integer(i) => f64::from(i),
                Value::Boolean(b) => f64::from(u8::from(b)),
                Value::String(_) => {
                    return Err(Error::Experiment(format!(
                        "--summary {}: a String variable has no numeric summary",
                        var.name
                    )));
                }
            };
            sums.add(x);
        }
        Ok(())
    }

    fn flush(&mut self) -> pgnn_cosim::Result<()> {
        Ok(())
    }
}

/// How a set ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Ok,
    /// The run returned an error (the FMU's or the master's).
    Failed,
    /// Its process died of a signal (a crashing FMU).
    Crashed,
    /// Killed after `--timeout`.
    Timeout,
    /// Ended by SIGINT/SIGTERM, or not started after one.
    Interrupted,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Crashed => "crashed",
            Status::Timeout => "timeout",
            Status::Interrupted => "interrupted",
        }
    }
}

/// One set's row of `summary.csv`, as `summaries/<name>.json` keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetResult {
    pub row: usize,
    pub name: String,
    pub parameters: Vec<(String, String)>,
    pub status: Status,
    /// Why it is not ok (empty when it is): the error, the signal or the timeout.
    pub reason: String,
    /// `variable:reduction` and value (empty unless ok).
    pub reductions: Vec<(String, String)>,
    pub wall_time_s: f64,
    /// The run's own summary line (steps, speed); not in `summary.csv`.
    #[serde(default)]
    pub summary: String,
}

/// The per-set file of `name` in `dir`.
pub fn result_path(dir: &std::path::Path, name: &str) -> std::path::PathBuf {
    dir.join(format!("{name}.json"))
}

impl SetResult {
    /// Writes `<dir>/<name>.json` whole (temporary file, then rename), so a
    /// reader (gather, a rerun) never sees half of one.
    pub fn write(&self, dir: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
        let path = result_path(dir, &self.name);
        let temp = tempfile::Builder::new()
            .prefix(&format!(".{}.", self.name))
            .suffix(".json.tmp")
            .tempfile_in(dir)?;
        serde_json::to_writer_pretty(temp.as_file(), self)?;
        temp.persist(&path)
            .map_err(|e| format!("{}: {}", path.display(), e.error))?;
        Ok(())
    }

    pub fn read(path: &std::path::Path) -> Result<SetResult, Box<dyn std::error::Error>> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?)
    }
}

/// The header of `summary.csv` is `name`, the parameters, `status`, `reason`, the
/// reductions, and last `wall_time_s` (the one column that differs between two runs of
/// the same sets).
pub const WALL_TIME_COLUMN: &str = "wall_time_s";

/// Writes `summary.csv` of `results` (sorted by row, then name), whole.
pub fn write_summary_csv(
    path: &std::path::Path,
    results: &[SetResult],
) -> Result<(), Box<dyn std::error::Error>> {
    let mut sorted: Vec<&SetResult> = results.iter().collect();
    sorted.sort_by(|a, b| (a.row, &a.name).cmp(&(b.row, &b.name)));
    let mut parameters: Vec<&str> = Vec::new();
    let mut reductions: Vec<&str> = Vec::new();
    for r in &sorted {
        for (p, _) in &r.parameters {
            if !parameters.contains(&p.as_str()) {
                parameters.push(p);
            }
        }
        for (c, _) in &r.reductions {
            if !reductions.contains(&c.as_str()) {
                reductions.push(c);
            }
        }
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    let temp = tempfile::Builder::new()
        .prefix(".summary.")
        .suffix(".csv.tmp")
        .tempfile_in(dir)?;
    {
        let mut w = csv::Writer::from_writer(temp.as_file());
        let mut header = vec!["name"];
        header.extend(&parameters);
        header.extend(["status", "reason"]);
        header.extend(&reductions);
        header.push(WALL_TIME_COLUMN);
        w.write_record(&header)?;
        let lookup = |pairs: &[(String, String)], key: &str| -> String {
            pairs
                .iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v.clone())
                .unwrap_or_default()
        };
        for r in &sorted {
            let mut row = vec![r.name.clone()];
            row.extend(parameters.iter().map(|p| lookup(&r.parameters, p)));
            row.push(r.status.name().to_owned());
            row.push(r.reason.clone());
            row.extend(reductions.iter().map(|c| lookup(&r.reductions, c)));
            row.push(format!("{:.3}", r.wall_time_s));
            w.write_record(&row)?;
        }
        w.flush()?;
    }
    temp.persist(path)
        .map_err(|e| format!("{}: {}", path.display(), e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_refuse() {
        let s: SummarySpec = "controller.e:mae,max,rms".parse().unwrap();
        assert_eq!(s.variable, "controller.e");
        assert_eq!(
            s.reductions,
            vec![Reduction::Mae, Reduction::Max, Reduction::Rms]
        );
        let e = "plant.y:median".parse::<SummarySpec>().unwrap_err();
        assert!(e.contains("unknown reduction `median`"), "{e}");
        assert!("plant.y".parse::<SummarySpec>().is_err());
        assert!(":final".parse::<SummarySpec>().is_err());
    }

    #[test]
    fn reductions_of_a_known_series() {
        let mut a = Accumulator::default();
        for x in [1.0, -3.0, 2.0] {
            a.add(x);
        }
        assert_eq!(a.value(Reduction::Final), 2.0);
        assert_eq!(a.value(Reduction::Mean), 0.0);
        assert_eq!(a.value(Reduction::Min), -3.0);
        assert_eq!(a.value(Reduction::Max), 2.0);
        assert_eq!(a.value(Reduction::MaxAbs), 3.0);
        assert_eq!(a.value(Reduction::Mae), 2.0);
        assert_eq!(a.value(Reduction::Rms), (14.0f64 / 3.0).sqrt());
        a.add(f64::NAN);
        assert!(a.value(Reduction::Max).is_nan() && a.value(Reduction::Min).is_nan());
        assert!(Accumulator::default().value(Reduction::Mean).is_nan());
    }

    #[test]
    fn summary_csv_is_ordered_by_row_with_wall_time_last() {
        let dir = tempfile::tempdir().unwrap();
        let result = |row: usize, name: &str, status: Status| SetResult {
            row,
            name: name.into(),
            parameters: vec![("a.k".into(), format!("{row}"))],
            status,
            reason: if status == Status::Ok {
                String::new()
            } else {
                "killed by SIGSEGV".into()
            },
            reductions: if status == Status::Ok {
                vec![("a.y:final".into(), "0.5".into())]
            } else {
                Vec::new()
            },
            wall_time_s: 0.25,
            summary: String::new(),
        };
        let path = dir.path().join("summary.csv");
        write_summary_csv(
            &path,
            &[result(2, "b", Status::Crashed), result(1, "a", Status::Ok)],
        )
        .unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "name,a.k,status,reason,a.y:final,wall_time_s\n\
             a,1,ok,,0.5,0.250\n\
             b,2,crashed,killed by SIGSEGV,,0.250\n"
        );
        // And a per-set file reads back what was written.
        let r = result(3, "c", Status::Ok);
        r.write(dir.path()).unwrap();
        assert_eq!(SetResult::read(&result_path(dir.path(), "c")).unwrap(), r);
    }
}
