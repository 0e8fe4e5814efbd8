//! Series-parallel regression data from the identification experiment (eq. (4)):
//! features from the measured `y` and the measured previous input `u(t-1)`, target
//! `u(t)`; stored by column (one vector per feature) for the block kernels.

use std::ops::Range;

use pgnn_network::{FeatureMap, MinMax};
use pgnn_physics::identification::IoData;

/// Largest magnitude of a force or feature training accepts: sums of a hundred thousand
/// squares stay finite (1e200 * 1e5), and no motor is measured in such numbers.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// Identification data that training (and the least-squares baselines it starts from)
/// cannot use: the solvers would meet infinities and NaNs and, in an SVD, never converge.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    /// The sample time is zero (a time column whose spacing rounds to 0) or not finite.
    #[error(
        "the sample time is {0} s: derivatives of y cannot be formed (does the time column increase by at least 1 ns per sample?)"
    )]
    SampleTime(f64),
    /// Too few samples for the features and the three blocks of the split.
    #[error("{0} samples are too few to train on (at least 10)")]
    TooFew(usize),
    /// A force or feature that is not finite or too large.
    #[error(
        "sample {sample}: {what} is {value:e}, beyond the {MAX_MAGNITUDE:e} training accepts (values alternating around 1e300, or a time step too small for the positions' differences)"
    )]
    Magnitude {
        /// The sample index.
        sample: usize,
        /// What: `u`, or a feature of the NNARX or physics-guided inputs.
        what: String,
        /// Its value.
        value: f64,
    },
}

/// Checks that every target and every feature of every kind is finite and below
/// [`MAX_MAGNITUDE`] on the usable samples: done before any fit, so that no solver sees
/// a number it cannot converge on.
pub fn check_data(data: &IoData) -> Result<(), DataError> {
    if !(data.ts > 0.0 && data.ts.is_finite()) {
        return Err(DataError::SampleTime(data.ts));
    }
    if data.u.len() < 10 || data.y.len() != data.u.len() {
        return Err(DataError::TooFew(data.u.len().min(data.y.len())));
    }
    let bad = |x: f64| !(x.abs() <= MAX_MAGNITUDE);
    for t in data.usable() {
        for (k, &u) in [data.u[t], data.u[t - 1]].iter().enumerate() {
            if bad(u) {
                return Err(DataError::Magnitude {
                    sample: t - k,
                    what: "u".into(),
                    value: u,
                });
            }
        }
        for map in [FeatureMap::Nnarx, FeatureMap::PhysicsGuided] {
            let x = map.features(&data.window(t), data.u[t - 1], data.ts);
            if let Some(i) = (0..map.dim()).find(|&i| bad(x[i])) {
                return Err(DataError::Magnitude {
                    sample: t,
                    what: format!("feature {} ({map:?})", map.names()[i]),
                    value: x[i],
                });
            }
        }
    }
    Ok(())
}

/// Raw features and targets of a range of samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// The feature map.
    pub map: FeatureMap,
    /// Feature columns, each as long as `target`.
    pub columns: Vec<Vec<f64>>,
    /// Target force `u(t)` \[N\].
    pub target: Vec<f64>,
}

impl Dataset {
    /// The samples `range` of `data` (indices from [`IoData::usable`]).
    pub fn from_io(data: &IoData, map: FeatureMap, range: Range<usize>) -> Self {
        let d = map.dim();
        let mut columns = vec![Vec::with_capacity(range.len()); d];
        let mut target = Vec::with_capacity(range.len());
        for t in range {
            let x = map.features(&data.window(t), data.u[t - 1], data.ts);
            for (i, col) in columns.iter_mut().enumerate() {
                col.push(x[i]);
            }
            target.push(data.u[t]);
        }
        Self {
            map,
            columns,
            target,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.target.len()
    }

    /// True without samples.
    pub fn is_empty(&self) -> bool {
        self.target.is_empty()
    }

    /// mapminmax ranges of the inputs and of the output on this data.
    pub fn ranges(&self) -> (MinMax, MinMax) {
        let d = self.columns.len();
        let mut input = MinMax {
            min: vec![f64::INFINITY; d],
            max: vec![f64::NEG_INFINITY; d],
        };
        for (i, col) in self.columns.iter().enumerate() {
            for &x in col {
                input.min[i] = input.min[i].min(x);
                input.max[i] = input.max[i].max(x);
            }
        }
        let output = MinMax::fit(1, self.target.iter().map(std::slice::from_ref));
        (input, output)
    }

    /// The data normalized with the given ranges.
    pub fn normalized(&self, input: &MinMax, output: &MinMax) -> Normalized {
        Normalized {
            columns: self
                .columns
                .iter()
                .enumerate()
                .map(|(i, c)| c.iter().map(|&x| input.apply(i, x)).collect())
                .collect(),
            target: self.target.iter().map(|&u| output.apply(0, u)).collect(),
        }
    }
}

/// Normalized features (by column) and targets.
#[derive(Debug, Clone, PartialEq)]
pub struct Normalized {
    /// Feature columns in [-1, 1] on the training data.
    pub columns: Vec<Vec<f64>>,
    /// Targets in [-1, 1] on the training data.
    pub target: Vec<f64>,
}

impl Normalized {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.target.len()
    }

    /// True without samples.
    pub fn is_empty(&self) -> bool {
        self.target.is_empty()
    }
}
