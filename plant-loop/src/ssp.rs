//! The motor loop as a standard SSP 1.0 system (`ClmLoop.ssp`, written by
//! `cargo xtask fmu`): the components and connections of [`LoopTopology`], with the FMUs
//! packed under `resources/`. The generic SSD writer is `pgnn_cosim::ssp::write_ssp`.

use std::path::Path;

use pgnn_cosim::ValueType;
use pgnn_cosim::ssp::model::{Component, Connectors, DefaultExperiment};
use pgnn_cosim::ssp::{ConnectorKind, SspConnection, SspConnector, SystemStructure, write_ssp};

use crate::topology::LoopTopology;

/// The system's name in `ClmLoop.ssp`.
pub const CLM_LOOP_NAME: &str = "ClmLoop";
/// Where `ClmLoop.ssp` holds the plant FMU.
pub const CLM_PLANT_SOURCE: &str = "resources/ClmPlant.fmu";
/// Where `ClmLoop.ssp` holds the controller FMU.
pub const CLM_CONTROLLER_SOURCE: &str = "resources/PgnnController.fmu";

/// The SSD of `topology` named `name`: the plant FMU at `plant_source`, the controller FMU
/// at `controller_source` (paths inside the SSP), each with its loop input and output as
/// Real connectors, and a default experiment from 0 to `stop_time`.
pub fn loop_ssd(
    topology: &LoopTopology,
    name: &str,
    plant_source: &str,
    controller_source: &str,
    stop_time: f64,
) -> SystemStructure {
    let mut ssd = SystemStructure::new(name);
    ssd.system.elements.components = topology
        .components()
        .iter()
        .zip([plant_source, controller_source])
        .map(|(c, source)| Component {
            name: c.name.into(),
            component_type: Some("application/x-fmu-sharedlibrary".into()),
            source: source.into(),
            connectors: Connectors {
                connectors: vec![
                    SspConnector::new(c.input, ConnectorKind::Input, ValueType::Real),
                    SspConnector::new(c.output, ConnectorKind::Output, ValueType::Real),
                ],
            },
            ..Default::default()
        })
        .collect();
    ssd.system.connections.connections = topology
        .connections()
        .iter()
        .map(|(from, to)| {
            SspConnection::new((from.component, from.variable), (to.component, to.variable))
        })
        .collect();
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(stop_time),
    });
    ssd
}

/// The SSD of `ClmLoop.ssp`: `ClmPlant` and `PgnnController` in the loop of
/// [`LoopTopology::clm`], from 0 to `stop_time`.
pub fn clm_loop_ssd(stop_time: f64) -> SystemStructure {
    loop_ssd(
        &LoopTopology::clm(),
        CLM_LOOP_NAME,
        CLM_PLANT_SOURCE,
        CLM_CONTROLLER_SOURCE,
        stop_time,
    )
}

/// Writes `ClmLoop.ssp` at `out` from the two FMUs: what `cargo xtask fmu` calls.
pub fn write_clm_loop_ssp(
    out: &Path,
    plant_fmu: &Path,
    controller_fmu: &Path,
    stop_time: f64,
) -> Result<(), pgnn_cosim::Error> {
    write_ssp(
        out,
        &clm_loop_ssd(stop_time),
        &[
            (CLM_PLANT_SOURCE, plant_fmu),
            (CLM_CONTROLLER_SOURCE, controller_fmu),
        ],
    )
}
