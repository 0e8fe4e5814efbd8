//! `modelDescription.xml` as the master reads it from an FMU: parsed, then validated.

use model_description::ModelDescription;

/// Parses and validates; an error is an answer, not a bug.
pub fn model_description(data: &[u8]) {
    let Some(xml) = super::text(data) else {
        return;
    };
    if let Ok(md) = ModelDescription::from_xml(xml) {
        let _ = md.validate();
        // What the master asks of a parsed description.
        for v in md.variables() {
            let _ = (v.base_type(), v.variability(), v.initial(), v.has_start());
        }
        let _ = md.to_xml();
    }
}
