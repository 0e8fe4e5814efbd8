//! The FMI 3.0 twin of an FMI 2.0 description: the writer entry for exporters that declare
//! their variables once and ship both versions.
//!
//! The mapping (FMI 3.0 appendix on the changes from FMI 2.0): `guid` becomes
//! `instantiationToken`; Real, Integer, Boolean, String and Enumeration variables become
//! Float64, Int32, Boolean, String and Enumeration ones with the same name, value
//! reference, causality, variability, initial, start, unit, bounds and declared type;
//! SimpleTypes become `Float64Type`, `Int32Type`, `BooleanType`, `StringType` and
//! `EnumerationType`; the ModelStructure's 1-based indices become value references, and
//! `Derivatives` becomes `ContinuousStateDerivative`. FMI 3.0 requires an independent
//! variable; one named [`INDEPENDENT_NAME`] is added when the FMI 2.0 description has
//! none. The co-simulation flags keep their meaning; those FMI 3.0 dropped (asynchronous
//! steps, memory callbacks, input interpolation) are left out, and the new ones are false
//! (no event mode, no early return, no intermediate update).
//!
//! FMI 2.0 lets two variables of different base types share a value reference; FMI 3.0
//! does not, and this mapping keeps value references as they are, so such a description
//! converts but does not validate ([`super::ValidationError::DuplicateValueReference`]).

use super::description::{CoSimulation, ModelDescription};
use super::enums::Causality;
use super::structure::{ModelStructure, Unknown};
use super::type_defs::{
    EnumerationItem, FloatType, IntegerType, TypeDefinition, TypeDefinitions, TypeKind,
};
use super::variables::{
    FloatAttributes, IntegerAttributes, ModelVariables, Variable, VariableKind,
};
use crate::enums::Variability;
use crate::{UnknownList, VariableType};

/// The name of the independent variable added to a description that has none.
pub const INDEPENDENT_NAME: &str = "time";

/// A ModelStructure index of the FMI 2.0 description that is not a variable.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("FMI 2.0 ModelStructure {list}: index {index} is not a variable index")]
pub struct ConversionError {
    pub list: &'static str,
    pub index: u32,
}

impl ModelDescription {
    /// The FMI 3.0 description of the same FMU (see the module's documentation for the
    /// mapping). When `md` has no independent variable, [`INDEPENDENT_NAME`] is added first,
    /// with the value reference one above the largest in use and the unit `s` if the
    /// description declares it.
    pub fn from_fmi2(md: &crate::ModelDescription) -> Result<ModelDescription, ConversionError> {
        let vr_at = |list: &'static str, index: u32| {
            md.variable_at(index)
                .map(|v| v.value_reference)
                .ok_or(ConversionError { list, index })
        };
        let mut variables = md
            .variables()
            .iter()
            .map(|v| variable(v, &vr_at))
            .collect::<Result<Vec<_>, _>>()?;
        if !variables
            .iter()
            .any(|v| v.causality == Causality::Independent)
        {
            let vr = md
                .variables()
                .iter()
                .map(|v| v.value_reference)
                .max()
                .map_or(0, |max| max + 1);
            let unit = md.unit_definitions.get("s").map(|u| u.name.clone());
            let mut time = Variable::new(
                INDEPENDENT_NAME,
                vr,
                VariableKind::Float64(FloatAttributes {
                    unit,
                    ..Default::default()
                }),
            );
            time.causality = Causality::Independent;
            time.variability = Some(Variability::Continuous);
            time.description = Some("Simulation time".into());
            variables.insert(0, time);
        }
        let list = |name: &'static str, l: &UnknownList| -> Result<Vec<Unknown>, ConversionError> {
            l.unknowns
                .iter()
                .map(|u| {
                    Ok(Unknown {
                        value_reference: vr_at(name, u.index)?,
                        dependencies: u
                            .dependencies
                            .as_ref()
                            .map(|d| d.iter().map(|&i| vr_at(name, i)).collect())
                            .transpose()?,
                        dependencies_kind: u.dependencies_kind.clone(),
                    })
                })
                .collect()
        };
        let ms = &md.model_structure;
        Ok(ModelDescription {
            fmi_version: "3.0".into(),
            model_name: md.model_name.clone(),
            instantiation_token: md.guid.clone(),
            description: md.description.clone(),
            author: md.author.clone(),
            version: md.version.clone(),
            copyright: md.copyright.clone(),
            license: md.license.clone(),
            generation_tool: md.generation_tool.clone(),
            generation_date_and_time: md.generation_date_and_time.clone(),
            variable_naming_convention: md.variable_naming_convention,
            model_exchange: None,
            co_simulation: md.co_simulation.as_ref().map(co_simulation),
            scheduled_execution: None,
            unit_definitions: md.unit_definitions.clone(),
            type_definitions: TypeDefinitions {
                types: md
                    .type_definitions
                    .types
                    .iter()
                    .filter_map(type_definition)
                    .collect(),
            },
            log_categories: md.log_categories.clone(),
            default_experiment: md.default_experiment.clone(),
            model_variables: ModelVariables { variables },
            model_structure: ModelStructure {
                outputs: list("Outputs", &ms.outputs)?,
                continuous_state_derivatives: list("Derivatives", &ms.derivatives)?,
                initial_unknowns: list("InitialUnknowns", &ms.initial_unknowns)?,
                ..Default::default()
            },
        })
    }
}

fn co_simulation(cs: &crate::CoSimulation) -> CoSimulation {
    CoSimulation {
        model_identifier: cs.model_identifier.clone(),
        needs_execution_tool: cs.needs_execution_tool,
        can_be_instantiated_only_once_per_process: cs.can_be_instantiated_only_once_per_process,
        can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state,
        can_serialize_fmu_state: cs.can_serialize_fmu_state,
        provides_directional_derivatives: cs.provides_directional_derivative,
        can_handle_variable_communication_step_size: cs.can_handle_variable_communication_step_size,
        max_output_derivative_order: cs.max_output_derivative_order,
        ..Default::default()
    }
}

fn causality(c: crate::Causality) -> Causality {
    use crate::Causality as C2;
    match c {
        C2::Parameter => Causality::Parameter,
        C2::CalculatedParameter => Causality::CalculatedParameter,
        C2::Input => Causality::Input,
        C2::Output => Causality::Output,
        C2::Local => Causality::Local,
        C2::Independent => Causality::Independent,
    }
}

/// A SimpleType as its FMI 3.0 type element; `None` for a SimpleType without one.
fn type_definition(t: &crate::SimpleType) -> Option<TypeDefinition> {
    let kind = if let Some(r) = &t.real {
        TypeKind::Float64(FloatType {
            quantity: r.quantity.clone(),
            unit: r.unit.clone(),
            display_unit: r.display_unit.clone(),
            relative_quantity: r.relative_quantity,
            unbounded: r.unbounded,
            min: r.min,
            max: r.max,
            nominal: r.nominal,
        })
    } else if let Some(i) = &t.integer {
        TypeKind::Int32(IntegerType {
            quantity: i.quantity.clone(),
            min: i.min,
            max: i.max,
        })
    } else if t.boolean.is_some() {
        TypeKind::Boolean
    } else if t.string.is_some() {
        TypeKind::String
    } else {
        let e = t.enumeration.as_ref()?;
        TypeKind::Enumeration {
            quantity: e.quantity.clone(),
            min: None,
            max: None,
            items: e
                .items
                .iter()
                .map(|i| EnumerationItem {
                    name: i.name.clone(),
                    value: i64::from(i.value),
                    description: i.description.clone(),
                })
                .collect(),
        }
    };
    Some(TypeDefinition {
        name: t.name.clone(),
        description: t.description.clone(),
        kind,
    })
}

fn variable(
    v: &crate::ScalarVariable,
    vr_at: &dyn Fn(&'static str, u32) -> Result<u32, ConversionError>,
) -> Result<Variable, ConversionError> {
    let kind = match &v.kind {
        VariableType::Real(r) => VariableKind::Float64(FloatAttributes {
            quantity: r.quantity.clone(),
            unit: r.unit.clone(),
            display_unit: r.display_unit.clone(),
            relative_quantity: r.relative_quantity,
            unbounded: r.unbounded,
            min: r.min,
            max: r.max,
            nominal: r.nominal,
            start: r.start.into_iter().collect(),
            derivative: r.derivative.map(|i| vr_at("derivative", i)).transpose()?,
            reinit: r.reinit,
        }),
        VariableType::Integer(i) => VariableKind::Int32(IntegerAttributes {
            quantity: i.quantity.clone(),
            min: i.min,
            max: i.max,
            start: i.start.into_iter().collect(),
        }),
        VariableType::Boolean(b) => VariableKind::Boolean {
            start: b.start.into_iter().collect(),
        },
        VariableType::String(s) => VariableKind::String {
            start: s.start.clone().into_iter().collect(),
        },
        VariableType::Enumeration(e) => VariableKind::Enumeration(IntegerAttributes {
            quantity: e.quantity.clone(),
            min: e.min.map(i64::from),
            max: e.max.map(i64::from),
            start: e.start.map(i64::from).into_iter().collect(),
        }),
    };
    let mut out = Variable::new(v.name.clone(), v.value_reference, kind);
    out.description = v.description.clone();
    out.causality = causality(v.causality);
    out.variability = v.variability;
    out.initial = v.initial;
    out.can_handle_multiple_set_per_time_instant = v.can_handle_multiple_set_per_time_instant;
    out.declared_type = v.kind.declared_type().map(str::to_owned);
    Ok(out)
}
