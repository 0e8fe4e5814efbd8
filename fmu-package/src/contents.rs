//! The parts of an FMU, before they are laid out in an archive.

use model_description::ModelDescription;

use crate::platform::Platform;

/// What an FMU holds, part by part; [`crate::write_fmu`] decides where each part goes.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuContents {
    /// The model description; its GUID is written as it is (the caller decides it, e.g.
    /// from the description's content, so that different FMUs get different GUIDs).
    pub model_description: ModelDescription,
    /// The shared library of each platform, as bytes.
    pub binaries: Vec<(Platform, Vec<u8>)>,
    /// Files under `resources/`: (path relative to `resources/`, bytes), in archive order.
    pub resources: Vec<(String, Vec<u8>)>,
    /// `documentation/index.html` ([`crate::documentation`] generates the usual page from
    /// the model description); `None` writes no documentation.
    pub documentation: Option<String>,
}

impl FmuContents {
    /// The co-simulation model identifier (names the binaries), if the description has
    /// a `<CoSimulation>` element.
    pub fn model_identifier(&self) -> Option<&str> {
        self.model_description
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.as_str())
    }

    /// The bytes of resource `name`, if the FMU has it.
    pub fn resource(&self, name: &str) -> Option<&[u8]> {
        self.resources
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| b.as_slice())
    }

    /// Replaces resource `name` with `bytes` where it is, or adds it last when it is new.
    pub fn set_resource(&mut self, name: &str, bytes: Vec<u8>) {
        match self.resources.iter_mut().find(|(n, _)| n == name) {
            Some((_, old)) => *old = bytes,
            None => self.resources.push((name.to_owned(), bytes)),
        }
    }
}
