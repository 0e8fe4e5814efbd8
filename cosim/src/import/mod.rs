//! FMU import: unpack a `.fmu`, parse its modelDescription, load `binaries/linux64`, resolve
//! the fmi2 functions, and drive instances through a typed, safe API.
//!
//! The C types, the function table and the variadic-logger shim are `fmi2-abi`'s; the
//! `unsafe` code of this crate is here: `logger` (the callback the shim forwards to),
//! [`fmu`] (loading the binary) and [`instance`] (the calls).

mod binary;
mod c_text;
pub mod fmu;
pub mod instance;
mod logger;
pub mod opened;
mod slave_impl;
pub(crate) use slave_impl::variables_of;

/// `fmi2Status` as the importer reasons with it (what [`crate::InstanceError::Fmi`] carries), as
/// an FMU passes it (in a [`LogMessage`]), and the question of an `fmi2Get*Status` call.
pub use fmi2_abi::{Fmi2Status, Fmi2StatusKind, Status};
pub use fmu::{Fmu, InstantiateOptions, OpenOptions};
pub use instance::{Fmu2Instance, InstanceState};
pub use logger::{LogMessage, LogSink};
pub use opened::OpenedFmus;
