//! The study through the FMUs: `ClmPlant.fmu` and a `PgnnController.fmu` carrying the
//! model as its shipped feedforward, co-simulated by this project's master (Gauss-Seidel,
//! h = Ts), recorded in memory.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use pgnn_cosim::Value;
use pgnn_cosim::algorithm::GaussSeidel;
use pgnn_cosim::execution::{Execution, Experiment};
use pgnn_cosim::import::Fmu;
use pgnn_cosim::observer::MemoryObserver;
use pgnn_cosim::system::System;
use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::Trace;
use pgnn_physics::identification::IoData;
use pgnn_physics::params::TS;
use pgnn_physics::trajectory::{BackAndForth, Preset};
use zip::write::SimpleFileOptions;

use super::evaluator::{Evaluator, StudyError};

/// Co-simulation of the FMUs by the pgnn master.
#[derive(Debug, Clone)]
pub struct CoSimulation {
    /// `ClmPlant.fmu`.
    pub plant: PathBuf,
    /// `PgnnController.fmu` from `cargo xtask fmu`: the template the model is put into.
    pub controller: PathBuf,
    /// Where the controller FMUs of the models are written.
    pub fmu_dir: PathBuf,
}

/// Writes a copy of the controller FMU `template` whose shipped model
/// (`resources/feedforward.json`) is `model`.
pub fn controller_fmu(
    template: &Path,
    model: &FeedforwardModel,
    out: &Path,
) -> Result<(), StudyError> {
    let mut zin = zip::ZipArchive::new(
        std::fs::File::open(template)
            .map_err(|e| format!("cannot open {}: {e}", template.display()))?,
    )?;
    let mut zout = zip::ZipWriter::new(
        std::fs::File::create(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?,
    );
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let shipped = format!("resources/{}", pgnn_models::DEFAULT_FILE);
    for i in 0..zin.len() {
        let mut entry = zin.by_index(i)?;
        let name = entry.name().to_owned();
        if name == shipped {
            continue;
        }
        if entry.is_dir() {
            zout.add_directory(name.as_str(), opts)?;
            continue;
        }
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes)?;
        zout.start_file(name.as_str(), opts)?;
        zout.write_all(&bytes)?;
    }
    zout.start_file(shipped.as_str(), opts)?;
    zout.write_all(model.to_json().as_bytes())?;
    zout.finish()?;
    Ok(())
}

impl CoSimulation {
    /// The controller FMU of model `name` (written by `prepare`).
    fn fmu_path(&self, name: &str) -> PathBuf {
        self.fmu_dir.join(format!("PgnnController-{name}.fmu"))
    }

    /// Runs plant + controller for `steps` steps with the controller's start values,
    /// recording `columns`; returns them by column (points 0..steps).
    fn run(
        &self,
        controller: &Path,
        start: &[(&str, Value)],
        columns: &[&str],
        steps: u64,
    ) -> Result<Vec<Vec<f64>>, StudyError> {
        let plant = Fmu::open(&self.plant)?;
        let ctrl = Fmu::open(controller)?;
        let mut system = System::new();
        system.add_slave(Box::new(plant.instantiate("plant")?))?;
        system.add_slave(Box::new(ctrl.instantiate("controller")?))?;
        system.connect("plant.y", "controller.y")?;
        system.connect("controller.u", "plant.u")?;
        let cols = columns
            .iter()
            .map(|c| system.resolve(c))
            .collect::<Result<Vec<_>, _>>()?;
        let starts = start
            .iter()
            .map(|(name, v)| Ok((system.resolve(&format!("controller.{name}"))?, v.clone())))
            .collect::<Result<Vec<_>, pgnn_cosim::Error>>()?;
        let mut observer = MemoryObserver::new(cols, 1);
        let mut algorithm = GaussSeidel::new();
        let experiment = Experiment {
            start: 0.0,
            stop: steps as f64 * TS,
            step: TS,
        };
        let mut exec = Execution::new(&mut system, &mut algorithm, experiment);
        exec.start_values = starts;
        exec.observers.push(&mut observer);
        exec.run()?;
        Ok((0..columns.len())
            .map(|i| observer.real_column(i)[..steps as usize].to_vec())
            .collect())
    }
}

impl Evaluator for CoSimulation {
    fn describe(&self) -> String {
        "ClmPlant.fmu and PgnnController.fmu co-simulated by the pgnn master (Gauss-Seidel, h = Ts)"
            .into()
    }

    fn identify(&self, seed: u64) -> Result<IoData, StudyError> {
        let cycle = BackAndForth::preset(Preset::Nominal, TS);
        let steps = 4 * cycle.cycle_samples();
        let seed = i32::try_from(seed).map_err(|_| {
            format!("the dither seed {seed} does not fit the FMU's Integer parameter")
        })?;
        let start = [
            ("feedforward", Value::String("none".into())),
            ("cycles", Value::Integer(4)),
            ("dither_std", Value::Real(80.0)),
            ("dither_hold", Value::Real(0.01)),
            ("dither_seed", Value::Integer(seed)),
        ];
        let mut cols = self.run(
            &self.controller,
            &start,
            &["controller.u", "plant.y"],
            steps,
        )?;
        let y = cols.pop().expect("two columns");
        let u = cols.pop().expect("two columns");
        Ok(IoData { ts: TS, u, y })
    }

    fn prepare(&self, name: &str, model: &FeedforwardModel) -> Result<(), StudyError> {
        controller_fmu(&self.controller, model, &self.fmu_path(name))
    }

    fn track(
        &self,
        name: &str,
        _model: &FeedforwardModel,
        preset: Preset,
    ) -> Result<Trace, StudyError> {
        let fmu = self.fmu_path(name);
        let steps = BackAndForth::preset(preset, TS).cycle_samples();
        let start = [
            ("feedforward", Value::String("default".into())),
            ("trajectory", Value::String(preset.name().into())),
            ("cycles", Value::Integer(1)),
        ];
        let names = [
            "controller.r",
            "plant.y",
            "controller.e",
            "controller.u_ff",
            "controller.u_fb",
            "controller.u",
        ];
        let mut c = self.run(&fmu, &start, &names, steps)?.into_iter();
        let mut next = || c.next().expect("six columns");
        let (r, y, e, u_ff, u_fb, u) = (next(), next(), next(), next(), next(), next());
        let t = (0..steps).map(|k| k as f64 * TS).collect();
        Ok(Trace {
            t,
            r,
            y,
            e,
            u_ff,
            u_fb,
            u,
        })
    }
}
