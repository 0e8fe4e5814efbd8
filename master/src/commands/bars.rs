//! The study's progress as indicatif bars (`pgnn reproduce`, `pgnn study`).

use std::sync::Mutex;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use pgnn_study::{Progress, Stage};

/// The study's progress as indicatif bars: all configurations, the current one's
/// restarts, and the closed-loop runs.
pub struct Bars {
    multi: MultiProgress,
    /// The bar of each stage while it runs: training, configuration, evaluation.
    bars: Mutex<[Option<ProgressBar>; 3]>,
}

impl Bars {
    /// No bars yet; each stage adds its own.
    pub fn new() -> Self {
        Self {
            multi: MultiProgress::new(),
            bars: Mutex::new([None, None, None]),
        }
    }

    fn slot(stage: Stage<'_>) -> usize {
        match stage {
            Stage::Training => 0,
            Stage::Configuration(_) => 1,
            Stage::Evaluation => 2,
        }
    }

    fn bar(&self, stage: Stage<'_>) -> Option<ProgressBar> {
        self.bars.lock().ok()?[Self::slot(stage)].clone()
    }
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .expect("valid template")
        .progress_chars("=> ")
}

impl Progress for Bars {
    fn start(&self, stage: Stage<'_>, total: u64) {
        let bar = self.multi.add(ProgressBar::new(total));
        match stage {
            Stage::Training => bar.set_style(style(
                "training     [{bar:30}] {pos}/{len} configurations {elapsed}",
            )),
            Stage::Configuration(name) => {
                bar.set_message(name.to_owned());
                bar.set_style(style("  {msg:<16} [{bar:30}] {pos}/{len} restarts"));
            }
            Stage::Evaluation => bar.set_style(style(
                "evaluating   [{bar:30}] {pos}/{len} closed-loop runs {elapsed}",
            )),
        }
        if let Ok(mut bars) = self.bars.lock() {
            bars[Self::slot(stage)] = Some(bar);
        }
    }

    fn advance(&self, stage: Stage<'_>) {
        if let Some(bar) = self.bar(stage) {
            bar.inc(1);
        }
    }

    fn finish(&self, stage: Stage<'_>) {
        let bar = self
            .bars
            .lock()
            .ok()
            .and_then(|mut bars| bars[Self::slot(stage)].take());
        if let Some(bar) = bar {
            bar.finish_and_clear();
        }
    }
}
