//! SSP 1.0 system structure files: `.ssd` (XML) and `.ssp` (a zip holding
//! `SystemStructure.ssd` and the FMUs under `resources/`).
//!
//! - [`model`]: the serde types, read prefix-agnostically and written with the standard's
//!   `ssd:`/`ssc:`/`ssv:` prefixes, so what [`mod@write`] produces is what [`read`] reads.
//! - [`validate`]: connections checked against the declared components and connectors.
//! - [`mod@load`]: opens the FMUs, instantiates the components, connects them and gathers the
//!   parameter bindings into a runnable [`crate::system::System`].
//! - [`mod@write`]: writes `.ssd` text and packs `.ssp` archives.

pub mod load;
pub mod model;
pub mod read;
pub mod validate;
pub mod write;

pub use load::{LoadOptions, LoadedSystem, load};
pub use model::{
    Component, ConnectorKind, ParameterSet, SspConnection, SspConnector, SspValue, SystemStructure,
};
pub use read::{SourceOptions, SspSource, parse_ssd, parse_ssv};
pub use write::write_ssp;
