//! Checks of an SSD against itself: unique names, and connections between existing
//! connectors of compatible kinds, each input driven at most once. Every error names the
//! connection as `element.connector -> element.connector`.

use std::collections::HashSet;
use std::path::Path;

use super::model::{ConnectorKind, SspConnection, SystemStructure};
use crate::error::{Error, Result};

pub fn validate(ssd: &SystemStructure, path: &Path) -> Result<()> {
    let ssp_error = |problem: String| Error::Ssp {
        path: path.to_owned(),
        problem,
    };
    let components = &ssd.system.elements.components;
    let mut names = HashSet::new();
    for c in components {
        if c.name.is_empty() || c.name.contains('.') {
            return Err(ssp_error(format!(
                "component name \"{}\" must be non-empty and free of dots",
                c.name
            )));
        }
        if !names.insert(c.name.as_str()) {
            return Err(ssp_error(format!(
                "two components are named \"{}\"",
                c.name
            )));
        }
        let mut connectors = HashSet::new();
        for k in &c.connectors.connectors {
            if !connectors.insert(k.name.as_str()) {
                return Err(ssp_error(format!(
                    "component \"{}\" declares connector \"{}\" twice",
                    c.name, k.name
                )));
            }
        }
    }
    let mut driven = HashSet::new();
    for connection in &ssd.system.connections.connections {
        check_connection(ssd, connection)?;
        let end = (
            connection.end_element.clone(),
            connection.end_connector.clone(),
        );
        if !driven.insert(end) {
            return Err(Error::Connection {
                connection: connection.to_string(),
                problem: format!(
                    "{}.{} is driven by more than one connection",
                    connection.end_element.as_deref().unwrap_or(""),
                    connection.end_connector
                ),
            });
        }
    }
    Ok(())
}

fn check_connection(ssd: &SystemStructure, c: &SspConnection) -> Result<()> {
    let problem = |p: String| Error::Connection {
        connection: c.to_string(),
        problem: p,
    };
    let end = |element: &Option<String>,
               connector: &str|
     -> Result<(ConnectorKind, Option<crate::value::ValueType>)> {
        let Some(element) = element else {
            return Err(problem(format!(
                "connector \"{connector}\" of the system itself: only connections between components are supported"
            )));
        };
        let component = ssd
            .component(element)
            .ok_or_else(|| problem(format!("no component named \"{element}\"")))?;
        let k = component.connector(connector).ok_or_else(|| {
            problem(format!(
                "component \"{element}\" has no connector \"{connector}\""
            ))
        })?;
        Ok((k.kind, k.value_type()))
    };
    let (start, start_type) = end(&c.start_element, &c.start_connector)?;
    let (stop, stop_type) = end(&c.end_element, &c.end_connector)?;
    use ConnectorKind as K;
    let source_ok = matches!(start, K::Output | K::Inout | K::CalculatedParameter);
    let target_ok = matches!(stop, K::Input | K::Inout | K::Parameter);
    if start == K::Input && stop == K::Input {
        return Err(problem("connects two inputs".into()));
    }
    if start == K::Output && stop == K::Output {
        return Err(problem("connects two outputs".into()));
    }
    if !source_ok {
        return Err(problem(format!(
            "starts at a connector of kind {start}, not an output"
        )));
    }
    if !target_ok {
        return Err(problem(format!(
            "ends at a connector of kind {stop}, not an input"
        )));
    }
    if let (Some(a), Some(b)) = (start_type, stop_type) {
        if a != b {
            return Err(problem(format!("connects a {a} to a {b}")));
        }
    }
    Ok(())
}
