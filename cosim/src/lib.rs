//! A co-simulation master for FMI 2.0 co-simulation FMUs, after libcosim's architecture.
//!
//! - [`isolate`]: each FMU instance in a child process (`--isolate`), behind a proxy
//!   [`Slave`], so a crashing FMU fails the run with a message instead of killing it.
//! - [`import`]: opens a `.fmu`, loads its linux64 binary and wraps one instance in a typed,
//!   safe [`import::Fmu2Instance`] (all FFI of the crate lives there).
//! - [`slave`]: the [`Slave`] trait the algorithms drive; FMU instances and test mocks
//!   implement it.
//! - [`system`]: slaves plus checked connections between their variables.
//! - [`ssp`]: reads and writes SSP 1.0 system structure files (`.ssd`, `.ssp`).
//! - [`algorithm`]: Gauss-Seidel (ordered by declared direct feedthrough) and Jacobi, fixed
//!   communication step.
//! - [`buffer`]: value buffers: variables of one slave and type read or set in one call
//!   (plans, recording, the isolation protocol).
//! - [`observer`]: CSV recording with decimation, whole rows only.
//! - [`result_file`]: the result CSV written beside its target, renamed into place at the end.
//! - [`execution`]: the run loop, start values, progress and summary.
//! - [`simulate`]: SSP file in, result CSV out, in one call (the CLI's back end).
//! - [`sets`]: the parameter sets file of a batch (one set per row, names unique).
//! - [`single_fmu`]: the same for one `.fmu` without an SSP, its inputs from an fmpy-style
//!   CSV ([`input`]).

pub mod algorithm;
pub mod buffer;
pub mod error;
pub mod execution;
pub mod import;
pub mod input;
pub mod isolate;
pub mod observer;
pub mod result_file;
pub mod sets;
pub mod signal;
pub mod simulate;
pub mod single_fmu;
pub mod slave;
pub mod ssp;
pub mod system;
mod unzip;
pub mod value;

pub use error::{Crash, Error, FmuLog, InstanceError, Result};
pub use model_description::{Causality, Variability};
pub use signal::signal_name;
pub use slave::{Slave, StepOutcome, ValueRef, VariableInfo};
/// The archive and input policy the master applies (its limits are the CLI's flags).
pub use untrusted_input;
pub use value::{Value, ValueType};
