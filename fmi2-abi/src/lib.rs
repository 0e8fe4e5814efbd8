//! The FMI 2.0 C ABI, declared once, by hand, for everything in the workspace that crosses
//! the FMI C boundary: the FMU side (`fmu-export`), the importer (`pgnn-cosim`) and the C-API
//! test harness (`fmi2-testkit`).
//!
//! - [`types`]: the C types of `fmi2TypesPlatform.h`, and `fmi2Type` / `fmi2StatusKind`.
//! - [`status`]: `fmi2Status` as the `c_int` that crosses the boundary ([`Fmi2Status`]) and as
//!   a Rust enum ([`Status`]), with a checked conversion: a number C sends that is not a
//!   status is an error value, never undefined behaviour.
//! - [`functions`]: the 34 co-simulation function-pointer types and their symbol names
//!   ([`symbols`]), from one table.
//! - [`callbacks`]: `fmi2CallbackFunctions` and the logger type.
//! - [`loader`] (feature `loader`): the function table resolved from a loaded library.
//! - [`logger_shim`] (feature `logger-shim`, needs a C compiler): the C function that formats
//!   the variadic log message for a Rust importer.
//!
//! Why by hand: the `fmi` crate (rust-fmi) takes these declarations from bindgen, so it needs
//! libclang on every machine that builds an FMU, for a few hundred lines of stable,
//! standardised C declarations. Without features the crate is plain Rust with no C
//! dependency, so the FMUs build without a C compiler; nothing in it assumes Linux.

pub mod callbacks;
pub mod functions;
#[cfg(feature = "loader")]
pub mod loader;
#[cfg(feature = "logger-shim")]
pub mod logger_shim;
pub mod status;
pub mod types;

pub use callbacks::*;
pub use functions::*;
#[cfg(feature = "loader")]
pub use loader::{Fmi2Functions, MissingFunction};
#[cfg(feature = "logger-shim")]
pub use logger_shim::{FormattedLogger, ShimCallbacks};
pub use status::{Fmi2Status, Status, UnknownStatus};
pub use types::*;
