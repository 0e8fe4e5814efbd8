//! The FMI 3.0 C ABI, declared once, by hand, beside the FMI 2.0 one (`fmi2-abi`), for
//! everything in the workspace that crosses the FMI 3.0 C boundary.
//!
//! - [`types`]: the C types of `fmi3PlatformTypes.h` and the enumerations of
//!   `fmi3FunctionTypes.h` that cross the boundary (`fmi3DependencyKind`,
//!   `fmi3IntervalQualifier`).
//! - [`status`]: `fmi3Status` as the `c_int` that crosses the boundary ([`Fmi3Status`]) and as
//!   a Rust enum ([`Status`]), with a checked conversion: a number C sends that is not a
//!   status is an error value, never undefined behaviour.
//! - [`functions`]: every function type of `fmi3FunctionTypes.h` (common, model exchange,
//!   co-simulation and scheduled execution) and its symbol name ([`symbols`]), from one
//!   table, so an importer can name what it does not support.
//! - [`callbacks`]: the five callback types and `fmi3InstanceEnvironment`.
//! - `loader` (feature `loader`): the function table resolved from a loaded library.
//!
//! Why by hand: for the same reason as the FMI 2.0 crate (no bindgen, so no libclang on
//! every machine that builds an FMU). FMI 3.0 has no variadic callback, so no C shim is
//! needed; the crate is plain Rust with no C dependency. Its tests compile C against the
//! standard's headers and compare sizes, alignments and enumerator values.
//!
//! No other crate declares an FMI 3.0 type or symbol name:
//! `fmi2-abi/tests/single_declaration.rs` scans the workspace for declarations of either
//! version outside the two ABI crates.

pub mod callbacks;
pub mod functions;
#[cfg(feature = "loader")]
pub mod loader;
pub mod status;
pub mod types;

pub use callbacks::*;
pub use functions::*;
#[cfg(feature = "loader")]
pub use loader::{Fmi3Functions, MissingFunction};
pub use status::{Fmi3Status, Status, UnknownStatus};
pub use types::*;
