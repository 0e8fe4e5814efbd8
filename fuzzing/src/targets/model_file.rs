//! A feedforward model file as the controller FMU and `pgnn` load it: parsed and checked
//! (`FeedforwardModel::from_json`, what `read` does after its capped read), then checked
//! for a controller at the file's own sample time, and a model that passes is evaluated.

use std::path::Path;

use pgnn_models::FeedforwardModel;
use pgnn_physics::feedforward::{InverseModel, Window};

/// Loads the model; one that loads is run on a few reference windows.
pub fn model_file(data: &[u8]) {
    let Some(text) = super::text(data) else {
        return;
    };
    let Ok(model) = FeedforwardModel::from_json(text, Path::new("model.json")) else {
        return;
    };
    let ts = model.ts().unwrap_or(1e-4);
    if model.check_fits(model.kind(), ts).is_err() {
        return;
    }
    let _ = model.describe();
    for (i, &(r, u_prev)) in [(0.0, 0.0), (0.01, 5.0), (-0.05, -100.0)]
        .iter()
        .enumerate()
    {
        let w = Window {
            next: r + 1e-6 * i as f64,
            now: r,
            prev: r - 1e-6,
            prev2: r - 2e-6,
        };
        let _ = model.force(&w, u_prev);
    }
}
