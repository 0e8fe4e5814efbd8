//! The study through the FMUs: a plant FMU and a `PgnnController.fmu` carrying the model
//! as its shipped feedforward, connected as [`LoopTopology`] says and co-simulated by this
//! project's master (Gauss-Seidel, h = Ts), recorded in memory.

use std::path::{Path, PathBuf};

use fmu_package::FmuContents;
use pgnn_cosim::Value;
use pgnn_cosim::algorithm::GaussSeidel;
use pgnn_cosim::execution::{Execution, Experiment};
use pgnn_cosim::import::Fmu;
use pgnn_cosim::observer::MemoryObserver;
use pgnn_cosim::system::System;
use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::Trace;
use pgnn_physics::identification::{ExperimentConfig, IoData};
use pgnn_physics::params::TS;
use pgnn_physics::trajectory::{BackAndForth, Preset};

use crate::controller_fmu::{read_template, write_controller_fmu};
use crate::error::StudyError;
use crate::evaluator::Evaluator;
use crate::topology::LoopTopology;

/// Co-simulation of a plant FMU and the controller FMUs by the pgnn master.
#[derive(Debug, Clone)]
pub struct CoSimulation {
    plant: PathBuf,
    controller: PathBuf,
    template: FmuContents,
    topology: LoopTopology,
    fmu_dir: PathBuf,
}

impl CoSimulation {
    /// The loop `topology` of the plant FMU `plant` and the controller FMU `controller`
    /// (`PgnnController.fmu` from `cargo xtask fmu`: the identification runs it as it is,
    /// and each model goes into a copy of it written to `fmu_dir`).
    pub fn new(
        plant: &Path,
        controller: &Path,
        topology: LoopTopology,
        fmu_dir: &Path,
    ) -> Result<Self, StudyError> {
        Ok(Self {
            plant: plant.to_owned(),
            controller: controller.to_owned(),
            template: read_template(controller)?,
            topology,
            fmu_dir: fmu_dir.to_owned(),
        })
    }

    /// The controller FMU of model `name` (written by `prepare`).
    pub fn fmu_path(&self, name: &str) -> PathBuf {
        self.fmu_dir.join(format!("PgnnController-{name}.fmu"))
    }

    /// Runs plant + controller for `steps` steps with the controller's start values,
    /// recording `columns`; returns them by column (points 0..steps).
    fn run(
        &self,
        controller: &Path,
        start: &[(&str, Value)],
        columns: &[String],
        steps: u64,
    ) -> Result<Vec<Vec<f64>>, StudyError> {
        let plant = Fmu::open(&self.plant)?;
        let ctrl = Fmu::open(controller)?;
        let mut system = System::new();
        system.add_slave(Box::new(plant.instantiate(LoopTopology::PLANT)?))?;
        system.add_slave(Box::new(ctrl.instantiate(LoopTopology::CONTROLLER)?))?;
        self.topology.connect(&mut system)?;
        let cols = columns
            .iter()
            .map(|c| system.resolve(c))
            .collect::<Result<Vec<_>, _>>()?;
        let starts = start
            .iter()
            .map(|(name, v)| {
                let port = LoopTopology::controller(name).to_string();
                Ok((system.resolve(&port)?, v.clone()))
            })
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
        let plant = self.plant.file_name().map_or_else(
            || self.plant.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        format!(
            "{plant} and PgnnController.fmu co-simulated by the pgnn master (Gauss-Seidel, h = Ts)"
        )
    }

    fn identify(&self, config: &ExperimentConfig) -> Result<IoData, StudyError> {
        if config.ts != TS {
            return Err(StudyError::Setting(format!(
                "the controller FMU samples at {TS} s, the experiment at {} s",
                config.ts
            )));
        }
        let integer = |name: &str, value: u64| {
            i32::try_from(value).map_err(|_| {
                StudyError::Setting(format!(
                    "the {name} {value} does not fit the controller FMU's Integer parameter"
                ))
            })
        };
        let start = [
            ("feedforward", Value::String("none".into())),
            ("trajectory", Value::String(config.preset.name().into())),
            (
                "cycles",
                Value::Integer(integer("cycle count", config.cycles)?),
            ),
            ("dither_std", Value::Real(config.dither.std_dev)),
            ("dither_hold", Value::Real(config.dither_hold_time())),
            (
                "dither_seed",
                Value::Integer(integer("dither seed", config.dither.seed)?),
            ),
        ];
        let columns = [
            LoopTopology::controller(LoopTopology::CONTROLLER_OUTPUT).to_string(),
            self.topology.plant_position().to_string(),
        ];
        let mut cols = self.run(&self.controller, &start, &columns, config.samples())?;
        let y = cols.pop().expect("two columns");
        let u = cols.pop().expect("two columns");
        Ok(IoData { ts: TS, u, y })
    }

    fn prepare(&self, name: &str, model: &FeedforwardModel) -> Result<(), StudyError> {
        write_controller_fmu(&self.template, model, &self.fmu_path(name))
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
        let controller = |v: &str| LoopTopology::controller(v).to_string();
        let names = [
            controller("r"),
            self.topology.plant_position().to_string(),
            controller("e"),
            controller("u_ff"),
            controller("u_fb"),
            controller(LoopTopology::CONTROLLER_OUTPUT),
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
