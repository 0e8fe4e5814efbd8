//! `pgnn_fmu._native`: the Rust side of the Python package `pgnn_fmu`. The package's
//! Python layer (`python/pgnn_fmu/__init__.py`) gives the public functions their
//! signatures, defaults, pandas and numpy types; these functions take and return plain
//! values: paths, numbers, JSON text, and columns of numbers as bytes (native-endian
//! `float64`), which the Python layer views with `numpy.frombuffer`.

mod cosim_run;
mod errors;
mod job;
mod settings;
mod workflow;

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use errors::Failure;
use settings::Limits;

/// `float64` values as bytes.
fn f64_bytes<'py>(py: Python<'py>, x: &[f64]) -> Bound<'py, PyBytes> {
    let mut out = Vec::with_capacity(x.len() * 8);
    for v in x {
        out.extend_from_slice(&v.to_ne_bytes());
    }
    PyBytes::new(py, &out)
}

/// Bytes of native-endian `float64` values as numbers.
fn f64s(bytes: &[u8]) -> PyResult<Vec<f64>> {
    if bytes.len() % 8 != 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "not a whole number of float64 values",
        ));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_ne_bytes(c.try_into().expect("8 bytes")))
        .collect())
}

/// Columns as a dict of bytes.
fn columns<'py>(py: Python<'py>, cols: &workflow::Columns) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, values) in cols {
        d.set_item(name, f64_bytes(py, values))?;
    }
    Ok(d)
}

fn json_text(v: &serde_json::Value) -> String {
    v.to_string()
}

/// Runs `f` on the job's thread and maps its failure.
fn immediate<T>(py: Python<'_>, f: impl FnOnce() -> Result<T, Failure>) -> PyResult<T> {
    f().map_err(|e| e.into_py(py))
}

#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (plant, controller, input, output, mass, fb_gain, fb_bandwidth, step, seed, cycles, dither_std, dither_hold, trajectory, distance, max_velocity, max_acceleration, max_jerk, ripple_amplitude, progress))]
fn identify<'py>(
    py: Python<'py>,
    plant: Option<PathBuf>,
    controller: Option<PathBuf>,
    input: Option<String>,
    output: Option<String>,
    mass: Option<f64>,
    fb_gain: Option<f64>,
    fb_bandwidth: Option<f64>,
    step: f64,
    seed: u64,
    cycles: Option<u64>,
    dither_std: Option<f64>,
    dither_hold: Option<f64>,
    trajectory: String,
    distance: Option<f64>,
    max_velocity: Option<f64>,
    max_acceleration: Option<f64>,
    max_jerk: Option<f64>,
    ripple_amplitude: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let args = workflow::Identify {
        plant,
        controller: settings::controller(controller),
        input,
        output,
        mass,
        fb_gain,
        fb_bandwidth,
        step,
        seed,
        cycles,
        dither_std,
        dither_hold,
        trajectory,
        limits: Limits {
            distance,
            max_velocity,
            max_acceleration,
            max_jerk,
        },
        ripple_amplitude,
    };
    let (meta, cols) = job::run(py, progress.as_ref(), move |rep| {
        workflow::identify(args, rep)
    })?;
    Ok((json_text(&meta), columns(py, &cols)?))
}

#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (path, name, time, u, y, kind, neurons, activation, restarts, seed, certify, threads, prefilter, progress))]
fn train<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    name: String,
    time: Option<Bound<'py, PyBytes>>,
    u: Option<Bound<'py, PyBytes>>,
    y: Option<Bound<'py, PyBytes>>,
    kind: String,
    neurons: usize,
    activation: String,
    restarts: usize,
    seed: u64,
    certify: bool,
    threads: Option<usize>,
    prefilter: String,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(String, String)> {
    let data = match (path, time, u, y) {
        (Some(p), ..) => workflow::Data::File(p),
        (None, Some(t), Some(u), Some(y)) => workflow::Data::Columns {
            name,
            t: f64s(t.as_bytes())?,
            u: f64s(u.as_bytes())?,
            y: f64s(y.as_bytes())?,
        },
        _ => {
            return Err(Failure::setting("give a data file or the columns time, u, y").into_py(py));
        }
    };
    let args = workflow::Train {
        data,
        kind,
        neurons,
        activation,
        restarts,
        seed,
        certify,
        threads,
        prefilter,
    };
    let trained = job::run(py, progress.as_ref(), move |rep| {
        workflow::train_model(args, rep)
    })?;
    Ok((trained.model, json_text(&trained.training)))
}

#[pyfunction]
fn model_read(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    immediate(py, || {
        Ok(pgnn_models::FeedforwardModel::read(&path)?.to_json())
    })
}

#[pyfunction]
fn model_info(py: Python<'_>, text: &str) -> PyResult<String> {
    immediate(py, || {
        let model = workflow::parse_model(text, "<model>")?;
        Ok(json_text(&workflow::model_info(&model)))
    })
}

#[pyfunction]
fn model_write(py: Python<'_>, text: &str, path: PathBuf) -> PyResult<()> {
    immediate(py, || {
        let model = workflow::parse_model(text, "<model>")?;
        model
            .write(&path)
            .map_err(|e| Failure::input(format!("cannot write {}: {e}", path.display())))
    })
}

#[pyfunction]
fn model_predict<'py>(
    py: Python<'py>,
    text: &str,
    r: Bound<'py, PyBytes>,
) -> PyResult<Bound<'py, PyBytes>> {
    let u = immediate(py, || {
        let model = workflow::parse_model(text, "<model>")?;
        let r = f64s(r.as_bytes()).map_err(|e| Failure::setting(e.to_string()))?;
        workflow::predict(model, r)
    })?;
    Ok(f64_bytes(py, &u))
}

#[pyfunction]
#[pyo3(signature = (text, out, controller, mass, fb_gain, fb_bandwidth))]
fn model_export(
    py: Python<'_>,
    text: &str,
    out: PathBuf,
    controller: Option<PathBuf>,
    mass: Option<f64>,
    fb_gain: Option<f64>,
    fb_bandwidth: Option<f64>,
) -> PyResult<String> {
    immediate(py, || {
        let model = workflow::parse_model(text, "<model>")?;
        let info = workflow::export(
            model,
            out,
            settings::controller(controller),
            (mass, fb_gain, fb_bandwidth),
        )?;
        Ok(json_text(&info))
    })
}

#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (plant, controller, input, output, trajectories, distance, max_velocity, max_acceleration, max_jerk, progress))]
fn evaluate<'py>(
    py: Python<'py>,
    plant: PathBuf,
    controller: PathBuf,
    input: Option<String>,
    output: Option<String>,
    trajectories: Vec<String>,
    distance: Option<f64>,
    max_velocity: Option<f64>,
    max_acceleration: Option<f64>,
    max_jerk: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(String, Bound<'py, PyList>)> {
    let args = workflow::Evaluate {
        plant,
        controller,
        input,
        output,
        trajectories,
        limits: Limits {
            distance,
            max_velocity,
            max_acceleration,
            max_jerk,
        },
    };
    let (meta, tracked) = job::run(py, progress.as_ref(), move |rep| {
        workflow::evaluate(args, rep)
    })?;
    let list = PyList::empty(py);
    for t in &tracked {
        list.append((
            t.name.clone(),
            t.mae_um,
            t.max_error_um,
            columns(py, &t.traces)?,
        ))?;
    }
    Ok((json_text(&meta), list))
}

#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (system, input, step, start_time, stop_time, algorithm, sets, record, decimation, isolate, call_timeout, progress))]
fn simulate<'py>(
    py: Python<'py>,
    system: PathBuf,
    input: Option<PathBuf>,
    step: Option<f64>,
    start_time: Option<f64>,
    stop_time: Option<f64>,
    algorithm: String,
    sets: Vec<(String, String)>,
    record: Vec<String>,
    decimation: u64,
    isolate: Option<(PathBuf, Vec<String>)>,
    call_timeout: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(String, Bound<'py, PyBytes>, Bound<'py, PyList>)> {
    let args = cosim_run::Simulate {
        system,
        input,
        step,
        start_time,
        stop_time,
        algorithm,
        sets,
        record,
        decimation,
        isolate,
        call_timeout,
    };
    let rec = job::run(py, progress.as_ref(), move |rep| {
        cosim_run::simulate(args, rep)
    })?;
    let list = PyList::empty(py);
    for (name, column) in &rec.columns {
        use cosim_run::Column;
        let (kind, values): (&str, Bound<'py, PyAny>) = match column {
            Column::Real(v) => ("f8", f64_bytes(py, v).into_any()),
            Column::Integer(v) => {
                let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_ne_bytes()).collect();
                ("i4", PyBytes::new(py, &bytes).into_any())
            }
            Column::Boolean(v) => {
                let bytes: Vec<u8> = v.iter().map(|&b| u8::from(b)).collect();
                ("?", PyBytes::new(py, &bytes).into_any())
            }
            Column::String(v) => ("O", PyList::new(py, v)?.into_any()),
        };
        list.append((name.clone(), kind, values))?;
    }
    Ok((json_text(&rec.summary), f64_bytes(py, &rec.time), list))
}

/// The study's settings from Python's arguments: `pgnn study` on a plant FMU, or
/// `pgnn reproduce` (the paper's plant through `ClmPlant.fmu`, or in process).
#[derive(Debug, Clone)]
struct StudyArgs {
    plant: Option<PathBuf>,
    controller: PathBuf,
    fmu_dir: PathBuf,
    in_process: bool,
    input: Option<String>,
    output: Option<String>,
    feedback: (Option<f64>, Option<f64>, Option<f64>),
    out: PathBuf,
    quick: bool,
    restarts: Option<usize>,
    seed: u64,
    train_seed: u64,
    extended: bool,
    certify: bool,
}

fn study_config(a: &StudyArgs) -> Result<pgnn_study::StudyConfig, Failure> {
    use pgnn_physics::identification::ExperimentConfig;
    use pgnn_study::{Simulation, StudyConfig};
    let restarts = a.restarts.unwrap_or(if a.quick {
        StudyConfig::QUICK_RESTARTS
    } else {
        StudyConfig::PAPER_RESTARTS
    });
    if restarts == 0 {
        return Err(Failure::setting("restarts must be at least 1"));
    }
    let base = match &a.plant {
        Some(plant) => {
            settings::require_file(plant, "the plant FMU")?;
            settings::require_file(&a.controller, "the controller FMU")?;
            let feedback = settings::feedback(a.feedback.0, a.feedback.1, a.feedback.2)?;
            let ports =
                pgnn_plant_loop::inspect_plant(plant, a.input.as_deref(), a.output.as_deref())?;
            let simulation = Simulation::CoSimulation {
                plant: plant.clone(),
                controller: a.controller.clone(),
                topology: ports.topology,
            };
            let base = StudyConfig::plant(&a.out, simulation, feedback);
            StudyConfig {
                experiment: ExperimentConfig {
                    feedback,
                    ..ExperimentConfig::paper(a.seed)
                },
                paper_plant: ports.true_params.is_some(),
                ideal: ports.true_params,
                ..base
            }
        }
        None => {
            let simulation = if a.in_process {
                Simulation::InProcess(pgnn_physics::params::PlantParams::default())
            } else {
                let simulation = Simulation::clm_fmus(&a.fmu_dir);
                if let Simulation::CoSimulation {
                    plant, controller, ..
                } = &simulation
                {
                    for f in [plant, controller] {
                        if !f.exists() {
                            return Err(Failure::input(format!(
                                "{} not found: build the FMUs with `cargo xtask fmu` first, or pass fmu_dir or in_process=True",
                                f.display()
                            )));
                        }
                    }
                }
                simulation
            };
            StudyConfig {
                experiment: ExperimentConfig::paper(a.seed),
                ..StudyConfig::paper(&a.out, simulation)
            }
        }
    };
    let base = if a.extended { base.extended() } else { base };
    let base = if a.certify { base.certified() } else { base };
    Ok(StudyConfig {
        restarts,
        train_seed: a.train_seed,
        quick: a.quick,
        ..base
    })
}

#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (plant, controller, fmu_dir, in_process, input, output, mass, fb_gain, fb_bandwidth, out, quick, restarts, seed, train_seed, extended, certify, progress))]
fn study<'py>(
    py: Python<'py>,
    plant: Option<PathBuf>,
    controller: Option<PathBuf>,
    fmu_dir: Option<PathBuf>,
    in_process: bool,
    input: Option<String>,
    output: Option<String>,
    mass: Option<f64>,
    fb_gain: Option<f64>,
    fb_bandwidth: Option<f64>,
    out: PathBuf,
    quick: bool,
    restarts: Option<usize>,
    seed: u64,
    train_seed: u64,
    extended: bool,
    certify: bool,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(String, Vec<String>)> {
    let fmu_dir = settings::fmu_dir(fmu_dir);
    let args = StudyArgs {
        plant,
        controller: controller.unwrap_or_else(|| fmu_dir.join("PgnnController.fmu")),
        fmu_dir,
        in_process,
        input,
        output,
        feedback: (mass, fb_gain, fb_bandwidth),
        out,
        quick,
        restarts,
        seed,
        train_seed,
        extended,
        certify,
    };
    job::run(py, progress.as_ref(), move |rep| {
        let config = study_config(&args)?;
        workflow::study(config, rep)
    })
}

/// The folder of the default FMUs (`ClmPlant.fmu`, `PgnnController.fmu`).
#[pyfunction]
#[pyo3(signature = (dir=None))]
fn default_fmu_dir(dir: Option<PathBuf>) -> PathBuf {
    settings::fmu_dir(dir)
}

/// The host process of one isolated FMU: serves the master on stdin and stdout.
#[pyfunction]
fn fmu_host(py: Python<'_>) -> PyResult<()> {
    py.detach(pgnn_cosim::isolate::serve_stdio)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    m.add_function(wrap_pyfunction!(train, m)?)?;
    m.add_function(wrap_pyfunction!(model_read, m)?)?;
    m.add_function(wrap_pyfunction!(model_info, m)?)?;
    m.add_function(wrap_pyfunction!(model_write, m)?)?;
    m.add_function(wrap_pyfunction!(model_predict, m)?)?;
    m.add_function(wrap_pyfunction!(model_export, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(default_fmu_dir, m)?)?;
    m.add_function(wrap_pyfunction!(fmu_host, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
