//! The consistency rules of FMI 2.0 that the XML schema does not check.
//!
//! Every rule reports all its violations (not just the first) so a generated description
//! with several mistakes is fixed in one round. Each error names the variable it is about.

mod error;
mod structure;
mod variables;

pub use error::ValidationError;

use crate::description::ModelDescription;

impl ModelDescription {
    /// Checks the description against the standard's rules; `Err` lists every violation.
    ///
    /// Rules: fmiVersion "2.0"; unique names; unique value references per base type (the
    /// project uses no alias variables, so a shared value reference is reported); legal
    /// causality/variability combinations and `initial` values (FMI 2.0 section 2.2.7
    /// tables); start values present/absent as those tables require; `unit`,
    /// `displayUnit` and `declaredType` declared; `derivative` pointing at a Real;
    /// ModelStructure `Outputs`, `Derivatives` and `InitialUnknowns` complete, ordered
    /// (Outputs and InitialUnknowns by index) and with valid dependency indices.
    pub fn validate(&self) -> Result<(), Vec<ValidationError>> {
        let mut errors = Vec::new();
        if self.fmi_version != "2.0" {
            errors.push(ValidationError::WrongFmiVersion(self.fmi_version.clone()));
        }
        variables::check(self, &mut errors);
        structure::check(self, &mut errors);
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }
}
