//! The data file options of every command that reads identification data (`pgnn train`):
//! the file, its column or variable names, and the sample time of data without a time
//! column ([`pgnn_plant_loop::data`]).

use std::path::PathBuf;

use pgnn_physics::identification::IoData;
use pgnn_plant_loop::data::{DataSpec, read_identification_data};

/// Identification data from a file.
#[derive(Debug, clap::Args)]
pub struct DataFileArgs {
    /// Identification data: CSV with a header (as `pgnn identify` writes it, or your own
    /// columns, named below; other columns ignored) or a MATLAB .mat file, classic (v5/v7,
    /// compressed or not) or v7.3, with vectors t, u, y (row or column, double or single);
    /// the sample time is taken from the time column or variable.
    #[arg(long)]
    pub data: PathBuf,
    /// The time column [s] of a CSV (default `time`) or variable of a .mat file (default `t`).
    #[arg(long, default_value = "time", conflicts_with = "ts")]
    pub time_column: String,
    /// The force column or variable [N].
    #[arg(long, default_value = "u")]
    pub input_column: String,
    /// The position column or variable [m].
    #[arg(long, default_value = "y")]
    pub output_column: String,
    /// The sample time [s] of data without a time column (a file that has one is refused).
    #[arg(long, value_parser = positive_seconds)]
    pub ts: Option<f64>,
}

fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("`{text}` is not a positive number of seconds")),
    }
}

impl DataFileArgs {
    /// The columns or variables to read.
    pub fn spec(&self) -> DataSpec {
        DataSpec {
            time: self.time_column.clone(),
            input: self.input_column.clone(),
            output: self.output_column.clone(),
            ts: self.ts,
        }
    }

    /// Reads and checks the data file.
    pub fn read(&self) -> Result<IoData, pgnn_plant_loop::LoopError> {
        read_identification_data(&self.data, &self.spec())
    }
}
