//! The fuzz targets, one per parser of input from others.

pub mod csv;
pub mod fmu_state;
mod model_description;
mod model_file;
mod ssd;

pub use csv::{batch_sets, data_file, input_csv, training_csv};
pub use fmu_state::{controller_state, plant_state};
pub use model_description::model_description;
pub use model_file::model_file;
pub use ssd::ssd;

/// The input as text, as the readers take it after `untrusted_input::read_text` (which
/// refuses what is not UTF-8).
fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}
