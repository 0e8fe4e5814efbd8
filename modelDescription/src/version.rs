//! Which FMI version a `modelDescription.xml` is written for, read from the root element
//! alone, so an importer can pick the parser (FMI 2.0 at the crate root, FMI 3.0 in
//! [`crate::fmi3`]) before parsing the rest.

use quick_xml::events::Event;

/// The FMI versions this crate parses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FmiVersion {
    /// `fmiVersion="2.0"`: [`crate::ModelDescription`].
    Fmi2,
    /// `fmiVersion="3.0"` (or a later 3.x): [`crate::fmi3::ModelDescription`].
    Fmi3,
}

/// Why the version of a description could not be told, or is not one this crate reads.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum VersionError {
    #[error("not a modelDescription: the XML cannot be read: {0}")]
    NotXml(String),
    #[error("not a modelDescription: the document has no root element")]
    NoRoot,
    #[error("not a modelDescription: the root element is <{0}>, not <fmiModelDescription>")]
    WrongRoot(String),
    #[error("the modelDescription has no fmiVersion attribute")]
    MissingVersion,
    #[error("the FMU is written for FMI {0}, which is not supported (only FMI 2.0 and 3.0 are)")]
    Fmi1(String),
    #[error(
        "fmiVersion \"{0}\" is not a version this importer knows (FMI 2.0 and 3.0 are supported)"
    )]
    Unknown(String),
}

impl std::fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FmiVersion::Fmi2 => "FMI 2.0",
            FmiVersion::Fmi3 => "FMI 3.0",
        })
    }
}

/// The FMI version of a `modelDescription.xml` text, from the root element's `fmiVersion`
/// (FMI 2.0 section 2.2.1: exactly "2.0"; FMI 3.0 section 2.4.1: "3.0", later minor
/// versions starting "3."). FMI 1.0 ("1.0") and anything else are errors that say so.
pub fn fmi_version(xml: &str) -> Result<FmiVersion, VersionError> {
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        let event = reader
            .read_event()
            .map_err(|e| VersionError::NotXml(e.to_string()))?;
        let root = match event {
            Event::Start(e) | Event::Empty(e) => e,
            Event::Eof => return Err(VersionError::NoRoot),
            _ => continue,
        };
        let name = String::from_utf8_lossy(root.local_name().as_ref()).into_owned();
        if name != "fmiModelDescription" {
            return Err(VersionError::WrongRoot(name));
        }
        for attribute in root.attributes() {
            let attribute = attribute.map_err(|e| VersionError::NotXml(e.to_string()))?;
            if attribute.key.as_ref() != b"fmiVersion" {
                continue;
            }
            let value = attribute
                .unescape_value()
                .map_err(|e| VersionError::NotXml(e.to_string()))?
                .trim()
                .to_owned();
            return match value.as_str() {
                "2.0" => Ok(FmiVersion::Fmi2),
                v if v == "3.0" || v.starts_with("3.") => Ok(FmiVersion::Fmi3),
                v if v == "1.0" || v.starts_with("1.") => Err(VersionError::Fmi1(value)),
                _ => Err(VersionError::Unknown(value)),
            };
        }
        return Err(VersionError::MissingVersion);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(version: &str) -> String {
        format!(
            "<?xml version=\"1.0\"?>\n<!-- c -->\n<fmiModelDescription modelName=\"m\" \
             fmiVersion=\"{version}\"><ModelVariables/></fmiModelDescription>"
        )
    }

    #[test]
    fn tells_the_two_versions_apart() {
        assert_eq!(fmi_version(&root("2.0")), Ok(FmiVersion::Fmi2));
        assert_eq!(fmi_version(&root("3.0")), Ok(FmiVersion::Fmi3));
        assert_eq!(fmi_version(&root("3.1")), Ok(FmiVersion::Fmi3));
        assert_eq!(FmiVersion::Fmi3.to_string(), "FMI 3.0");
    }

    #[test]
    fn other_versions_and_documents_are_clear_errors() {
        let err = fmi_version(&root("1.0")).unwrap_err();
        assert_eq!(err, VersionError::Fmi1("1.0".into()));
        assert_eq!(
            err.to_string(),
            "the FMU is written for FMI 1.0, which is not supported (only FMI 2.0 and 3.0 are)"
        );
        assert_eq!(
            fmi_version(&root("2.1")),
            Err(VersionError::Unknown("2.1".into()))
        );
        assert_eq!(
            fmi_version("<ssd:SystemStructureDescription/>"),
            Err(VersionError::WrongRoot("SystemStructureDescription".into()))
        );
        assert_eq!(
            fmi_version("<fmiModelDescription modelName=\"m\"/>"),
            Err(VersionError::MissingVersion)
        );
        assert_eq!(
            fmi_version("<?xml version=\"1.0\"?>"),
            Err(VersionError::NoRoot)
        );
        assert!(matches!(
            fmi_version("<fmiModelDescription fmiVersion=\"2.0></x>"),
            Err(VersionError::NotXml(_))
        ));
    }
}
