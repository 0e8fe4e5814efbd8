//! Reading and writing the XML text.

use serde::Serialize;

use crate::description::ModelDescription;

/// Why a description could not be written or parsed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("cannot write modelDescription XML: {0}")]
    Write(#[from] quick_xml::SeError),
    #[error("cannot parse modelDescription XML: {0}")]
    Parse(#[from] quick_xml::DeError),
}

const HEADER: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

/// `value` as a pretty-printed (2-space) UTF-8 document with XML declaration; the one
/// writer of both versions' descriptions.
pub(crate) fn write<T: Serialize>(value: &T) -> Result<String, Error> {
    let mut out = String::from(HEADER);
    let mut ser = quick_xml::se::Serializer::new(&mut out);
    ser.indent(' ', 2);
    value.serialize(ser)?;
    out.push('\n');
    Ok(out)
}

impl ModelDescription {
    /// The description as a pretty-printed (2-space) UTF-8 document with XML declaration.
    pub fn to_xml(&self) -> Result<String, Error> {
        write(self)
    }

    /// Parses a description; unknown attributes and elements are ignored.
    pub fn from_xml(xml: &str) -> Result<Self, Error> {
        Ok(quick_xml::de::from_str(xml)?)
    }
}
