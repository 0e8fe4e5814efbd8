//! FMU import: unpack a `.fmu`, parse its modelDescription, load `binaries/linux64`, resolve
//! the fmi2 functions, and drive instances through a typed, safe API.
//!
//! All `unsafe` code of the crate is in this module: [`ffi`] (the C types and the function
//! table), [`logger`] (the callback the C shim forwards to) and [`instance`] (the calls).

mod ffi;
pub mod fmu;
pub mod instance;
mod logger;
mod slave_impl;
pub mod status;

pub use fmu::{Fmu, InstantiateOptions};
pub use instance::{Fmu2Instance, InstanceState};
pub use logger::{LogMessage, LogSink};
pub use status::Status;
