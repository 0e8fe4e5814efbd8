//! The SSP 1.0 elements the master uses, as serde types.
//!
//! Reading matches local names (quick-xml ignores prefixes), so any prefix or a default
//! namespace works; writing uses the standard prefixes and declares their namespaces.
//! Unknown elements and attributes (geometry, annotations, signal dictionaries) are ignored.

use serde::{Deserialize, Serialize};

use crate::value::{Value, ValueType};

pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// `<ssd:SystemStructureDescription>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
pub struct SystemStructure {
    #[serde(
        rename(serialize = "@xmlns:ssd"),
        skip_deserializing,
        default = "ns_ssd"
    )]
    pub xmlns_ssd: String,
    #[serde(
        rename(serialize = "@xmlns:ssc"),
        skip_deserializing,
        default = "ns_ssc"
    )]
    pub xmlns_ssc: String,
    #[serde(
        rename(serialize = "@xmlns:ssv"),
        skip_deserializing,
        default = "ns_ssv"
    )]
    pub xmlns_ssv: String,
    #[serde(rename = "@version")]
    pub version: String,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename(serialize = "ssd:System", deserialize = "System"))]
    pub system: SspSystem,
    #[serde(
        rename(serialize = "ssd:DefaultExperiment", deserialize = "DefaultExperiment"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub default_experiment: Option<DefaultExperiment>,
}

fn ns_ssd() -> String {
    NS_SSD.into()
}
fn ns_ssc() -> String {
    NS_SSC.into()
}
fn ns_ssv() -> String {
    NS_SSV.into()
}

impl SystemStructure {
    /// An empty system structure named `name`, with the standard's namespaces.
    pub fn new(name: &str) -> Self {
        SystemStructure {
            xmlns_ssd: ns_ssd(),
            xmlns_ssc: ns_ssc(),
            xmlns_ssv: ns_ssv(),
            version: "1.0".into(),
            name: name.into(),
            system: SspSystem {
                name: name.into(),
                ..Default::default()
            },
            default_experiment: None,
        }
    }

    pub fn component(&self, name: &str) -> Option<&Component> {
        self.system
            .elements
            .components
            .iter()
            .find(|c| c.name == name)
    }
}

/// `<ssd:System>`: the top-level system (nested systems are not supported).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SspSystem {
    #[serde(rename = "@name")]
    pub name: String,
    /// Bindings of the system itself; parameter names are `component.variable`.
    #[serde(
        rename(serialize = "ssd:ParameterBindings", deserialize = "ParameterBindings"),
        default,
        skip_serializing_if = "ParameterBindings::is_empty"
    )]
    pub parameter_bindings: ParameterBindings,
    #[serde(rename(serialize = "ssd:Elements", deserialize = "Elements"), default)]
    pub elements: Elements,
    #[serde(
        rename(serialize = "ssd:Connections", deserialize = "Connections"),
        default,
        skip_serializing_if = "Connections::is_empty"
    )]
    pub connections: Connections,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Elements {
    #[serde(
        rename(serialize = "ssd:Component", deserialize = "Component"),
        default
    )]
    pub components: Vec<Component>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Connections {
    #[serde(
        rename(serialize = "ssd:Connection", deserialize = "Connection"),
        default
    )]
    pub connections: Vec<SspConnection>,
}

impl Connections {
    pub fn is_empty(&self) -> bool {
        self.connections.is_empty()
    }
}

/// `<ssd:Component>`: an FMU instance.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Component {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@type", skip_serializing_if = "Option::is_none", default)]
    pub component_type: Option<String>,
    /// URI of the FMU relative to the SSD (e.g. `resources/ClmPlant.fmu`).
    #[serde(rename = "@source")]
    pub source: String,
    #[serde(
        rename(serialize = "ssd:Connectors", deserialize = "Connectors"),
        default
    )]
    pub connectors: Connectors,
    #[serde(
        rename(serialize = "ssd:ParameterBindings", deserialize = "ParameterBindings"),
        default,
        skip_serializing_if = "ParameterBindings::is_empty"
    )]
    pub parameter_bindings: ParameterBindings,
}

impl Component {
    pub fn connector(&self, name: &str) -> Option<&SspConnector> {
        self.connectors.connectors.iter().find(|c| c.name == name)
    }
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Connectors {
    #[serde(
        rename(serialize = "ssd:Connector", deserialize = "Connector"),
        default
    )]
    pub connectors: Vec<SspConnector>,
}

/// `kind` of a connector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum ConnectorKind {
    Input,
    Output,
    Inout,
    Parameter,
    CalculatedParameter,
}

impl std::fmt::Display for ConnectorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::Inout => "inout",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
        };
        f.write_str(s)
    }
}

/// An empty type element such as `<ssc:Real/>`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Empty {}

/// `<ssd:Connector name kind>` with its optional type element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SspConnector {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@kind")]
    pub kind: ConnectorKind,
    #[serde(
        rename(serialize = "ssc:Real", deserialize = "Real"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub real: Option<Empty>,
    #[serde(
        rename(serialize = "ssc:Integer", deserialize = "Integer"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub integer: Option<Empty>,
    #[serde(
        rename(serialize = "ssc:Boolean", deserialize = "Boolean"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub boolean: Option<Empty>,
    #[serde(
        rename(serialize = "ssc:String", deserialize = "String"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub string: Option<Empty>,
}

impl SspConnector {
    /// A connector with a type element.
    pub fn new(name: &str, kind: ConnectorKind, ty: ValueType) -> Self {
        let mut c = SspConnector {
            name: name.into(),
            kind,
            real: None,
            integer: None,
            boolean: None,
            string: None,
        };
        let slot = match ty {
            ValueType::Real => &mut c.real,
            ValueType::Integer => &mut c.integer,
            ValueType::Boolean => &mut c.boolean,
            ValueType::String => &mut c.string,
        };
        *slot = Some(Empty {});
        c
    }

    /// The declared type, if any.
    pub fn value_type(&self) -> Option<ValueType> {
        if self.real.is_some() {
            Some(ValueType::Real)
        } else if self.integer.is_some() {
            Some(ValueType::Integer)
        } else if self.boolean.is_some() {
            Some(ValueType::Boolean)
        } else if self.string.is_some() {
            Some(ValueType::String)
        } else {
            None
        }
    }
}

/// `<ssd:Connection startElement startConnector endElement endConnector>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SspConnection {
    #[serde(
        rename = "@startElement",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub start_element: Option<String>,
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    #[serde(
        rename = "@endElement",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub end_element: Option<String>,
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
}

impl SspConnection {
    pub fn new(start: (&str, &str), end: (&str, &str)) -> Self {
        SspConnection {
            start_element: Some(start.0.into()),
            start_connector: start.1.into(),
            end_element: Some(end.0.into()),
            end_connector: end.1.into(),
        }
    }
}

impl std::fmt::Display for SspConnection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let side = |e: &Option<String>, c: &str| match e {
            Some(e) => format!("{e}.{c}"),
            None => c.to_owned(),
        };
        write!(
            f,
            "{} -> {}",
            side(&self.start_element, &self.start_connector),
            side(&self.end_element, &self.end_connector)
        )
    }
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterBindings {
    #[serde(
        rename(serialize = "ssd:ParameterBinding", deserialize = "ParameterBinding"),
        default
    )]
    pub bindings: Vec<ParameterBinding>,
}

impl ParameterBindings {
    pub fn is_empty(&self) -> bool {
        self.bindings.is_empty()
    }
}

/// `<ssd:ParameterBinding>`: values from an `.ssv` file (`source`) or inline.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterBinding {
    #[serde(rename = "@source", skip_serializing_if = "Option::is_none", default)]
    pub source: Option<String>,
    /// Removed from the front of each parameter name before it is matched.
    #[serde(rename = "@prefix", skip_serializing_if = "Option::is_none", default)]
    pub prefix: Option<String>,
    #[serde(
        rename(serialize = "ssd:ParameterValues", deserialize = "ParameterValues"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub values: Option<ParameterValues>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterValues {
    #[serde(rename(serialize = "ssv:ParameterSet", deserialize = "ParameterSet"))]
    pub parameter_set: ParameterSet,
}

/// `<ssv:ParameterSet>`, inline or as the root of an `.ssv` file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "ssv:ParameterSet")]
pub struct ParameterSet {
    #[serde(
        rename(serialize = "@xmlns:ssv"),
        skip_serializing_if = "Option::is_none",
        skip_deserializing
    )]
    pub xmlns_ssv: Option<String>,
    #[serde(rename = "@version", default = "version_1")]
    pub version: String,
    #[serde(rename = "@name", default)]
    pub name: String,
    #[serde(
        rename(serialize = "ssv:Parameters", deserialize = "Parameters"),
        default
    )]
    pub parameters: Parameters,
}

fn version_1() -> String {
    "1.0".into()
}

impl ParameterSet {
    /// A parameter set of `(name, value)` pairs.
    pub fn new(name: &str, values: &[(&str, Value)]) -> Self {
        ParameterSet {
            xmlns_ssv: None,
            version: version_1(),
            name: name.into(),
            parameters: Parameters {
                parameters: values
                    .iter()
                    .map(|(n, v)| SspParameter::new(n, v))
                    .collect(),
            },
        }
    }
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Parameters {
    #[serde(
        rename(serialize = "ssv:Parameter", deserialize = "Parameter"),
        default
    )]
    pub parameters: Vec<SspParameter>,
}

/// `<ssv:Parameter name>` with one value element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SspParameter {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename(serialize = "ssv:Real", deserialize = "Real"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub real: Option<SspValue<f64>>,
    #[serde(
        rename(serialize = "ssv:Integer", deserialize = "Integer"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub integer: Option<SspValue<i32>>,
    #[serde(
        rename(serialize = "ssv:Boolean", deserialize = "Boolean"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub boolean: Option<SspValue<bool>>,
    #[serde(
        rename(serialize = "ssv:String", deserialize = "String"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub string: Option<SspValue<String>>,
    /// `<ssv:Enumeration value="item"/>`: an item of the target's Enumeration, by name.
    #[serde(
        rename(serialize = "ssv:Enumeration", deserialize = "Enumeration"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub enumeration: Option<SspValue<String>>,
}

/// `<ssv:Real value=".."/>` and its siblings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SspValue<T> {
    #[serde(rename = "@value")]
    pub value: T,
}

impl SspParameter {
    pub fn new(name: &str, value: &Value) -> Self {
        let mut p = SspParameter {
            name: name.into(),
            real: None,
            integer: None,
            boolean: None,
            string: None,
            enumeration: None,
        };
        match value {
            Value::Real(x) => p.real = Some(SspValue { value: *x }),
            Value::Integer(x) => p.integer = Some(SspValue { value: *x }),
            Value::Boolean(x) => p.boolean = Some(SspValue { value: *x }),
            Value::String(x) => p.string = Some(SspValue { value: x.clone() }),
        }
        p
    }

    /// The value, or `None` when the parameter has no (supported) value element.
    pub fn value(&self) -> Option<Value> {
        if let Some(v) = &self.real {
            Some(Value::Real(v.value))
        } else if let Some(v) = &self.integer {
            Some(Value::Integer(v.value))
        } else if let Some(v) = &self.boolean {
            Some(Value::Boolean(v.value))
        } else {
            // An item name, looked up in the target's Enumeration type when bound.
            self.string
                .as_ref()
                .or(self.enumeration.as_ref())
                .map(|v| Value::String(v.value.clone()))
        }
    }
}

/// `<ssd:DefaultExperiment startTime stopTime>`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(
        rename = "@startTime",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub start_time: Option<f64>,
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none", default)]
    pub stop_time: Option<f64>,
}
