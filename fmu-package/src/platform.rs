//! The platforms an FMU can carry a binary for, with the folder names of FMI 2.0
//! (section 2.3: `binaries/<platform>/`) and their shared-library conventions.

use std::fmt;

/// A platform of FMI 2.0's `binaries/` folder. Adding one is a variant here plus its
/// three properties below; the packaging and reading follow from them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Platform {
    /// 64-bit Linux: `binaries/linux64/<id>.so` (x86-64; importers that name the folder
    /// by system and word size, as fmpy 0.3.x does, load it on 64-bit ARM Linux too).
    Linux64,
    /// 64-bit Windows (x86-64): `binaries/win64/<id>.dll`.
    Win64,
}

impl Platform {
    /// Every platform this crate knows, in the order their binaries are written.
    pub const ALL: [Platform; 2] = [Platform::Linux64, Platform::Win64];

    /// The folder name under `binaries/` (FMI 2.0 section 2.3).
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
        }
    }

    /// The shared-library extension, without the dot.
    pub fn library_extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
        }
    }

    /// The file name cargo gives the cdylib of library `lib_name` on this platform
    /// (`libfmu_plant.so` for `fmu_plant`), where a build task finds it.
    pub fn cdylib_file_name(self, lib_name: &str) -> String {
        match self {
            Platform::Linux64 => format!("lib{lib_name}.so"),
            Platform::Win64 => format!("{lib_name}.dll"),
        }
    }

    /// The platform of a folder name under `binaries/`.
    pub fn from_folder(folder: &str) -> Option<Platform> {
        Self::ALL.into_iter().find(|p| p.folder() == folder)
    }

    /// The archive entry of the binary of model `model_identifier`.
    pub fn binary_entry(self, model_identifier: &str) -> String {
        format!(
            "{}{}/{model_identifier}.{}",
            crate::BINARIES,
            self.folder(),
            self.library_extension()
        )
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.folder())
    }
}
