//! Series-parallel regression data from the identification experiment (eq. (4)):
//! features from the measured `y` and the measured previous input `u(t-1)`, target
//! `u(t)`; stored by column (one vector per feature) for the block kernels.

use std::ops::Range;

use pgnn_network::{FeatureMap, MinMax};
use pgnn_physics::identification::IoData;

/// Raw features and targets of a range of samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// The feature map.
    pub map: FeatureMap,
    /// Feature columns, each as long as `target`.
    pub columns: Vec<Vec<f64>>,
    /// Target force `u(t)` [N].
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
