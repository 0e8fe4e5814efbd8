//! `SystemStructure.ssd` and `.ssv` files as the master reads them from an SSP: parsed,
//! then the SSD validated (connections, connector types, names).

use std::path::Path;

use pgnn_cosim::ssp::{parse_ssd, parse_ssv, validate::validate};

/// Parses the input as an SSD (validating a parsed one) and as an `.ssv`.
pub fn ssd(data: &[u8]) {
    let Some(xml) = super::text(data) else {
        return;
    };
    let path = Path::new("SystemStructure.ssd");
    if let Ok(ssd) = parse_ssd(xml, path) {
        let _ = validate(&ssd, path);
        let _ = ssd.to_xml();
    }
    let _ = parse_ssv(xml, Path::new("parameters.ssv"));
}
