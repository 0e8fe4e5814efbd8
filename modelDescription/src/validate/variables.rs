//! Rules about single variables and the variable list (names, value references, the
//! causality/variability/initial tables, start values, units and types).

use std::collections::HashMap;

use super::ValidationError as E;
use crate::description::ModelDescription;
use crate::enums::{BaseType, Causality, Initial, Variability, combination_is_legal};
use crate::variables::{ScalarVariable, VariableType};

pub(super) fn check(md: &ModelDescription, errors: &mut Vec<E>) {
    unique_names(md, errors);
    unique_value_references(md, errors);
    let mut independent_seen = false;
    for v in md.variables() {
        if v.causality == Causality::Independent {
            if independent_seen {
                errors.push(E::MultipleIndependent {
                    name: v.name.clone(),
                });
            }
            independent_seen = true;
        }
        if causality_variability(v, errors) {
            initial_and_start(v, errors);
        }
        units_and_types(md, v, errors);
        derivative_target(md, v, errors);
    }
}

fn unique_names(md: &ModelDescription, errors: &mut Vec<E>) {
    let mut seen = HashMap::new();
    for v in md.variables() {
        if seen.insert(v.name.as_str(), ()).is_some() {
            errors.push(E::DuplicateName {
                name: v.name.clone(),
            });
        }
    }
}

fn unique_value_references(md: &ModelDescription, errors: &mut Vec<E>) {
    let mut seen: HashMap<(BaseType, u32), &str> = HashMap::new();
    for v in md.variables() {
        // Enumerations are read and written with fmi2Get/SetInteger, so they share the
        // Integer value-reference space.
        let base = match v.base_type() {
            BaseType::Enumeration => BaseType::Integer,
            other => other,
        };
        let key = (base, v.value_reference);
        if let Some(other) = seen.insert(key, &v.name) {
            errors.push(E::DuplicateValueReference {
                name: v.name.clone(),
                other: other.to_owned(),
                base_type: key.0,
                value_reference: key.1,
            });
            seen.insert(key, other);
        }
    }
}

/// Reports an illegal combination; returns whether the initial/start checks make sense.
fn causality_variability(v: &ScalarVariable, errors: &mut Vec<E>) -> bool {
    let variability = v.variability();
    if variability == Variability::Continuous && v.base_type() != BaseType::Real {
        errors.push(E::ContinuousNonReal {
            name: v.name.clone(),
            base_type: v.base_type(),
        });
        return false;
    }
    if !combination_is_legal(v.causality, variability) {
        errors.push(E::IllegalCausalityVariability {
            name: v.name.clone(),
            causality: v.causality,
            variability,
        });
        return false;
    }
    true
}

fn initial_and_start(v: &ScalarVariable, errors: &mut Vec<E>) {
    let variability = v.variability();
    let allowed = Initial::allowed_for(v.causality, variability);
    if let Some(initial) = v.initial.filter(|i| !allowed.contains(i)) {
        errors.push(E::IllegalInitial {
            name: v.name.clone(),
            initial,
            causality: v.causality,
            variability,
        });
        return;
    }
    let name = || v.name.clone();
    match (v.causality, v.initial(), v.has_start()) {
        (Causality::Independent, _, true) => {
            errors.push(E::ForbiddenStart {
                name: name(),
                reason: "causality independent",
            });
        }
        (Causality::Input, _, false) => {
            errors.push(E::MissingStart {
                name: name(),
                reason: "causality input",
            });
        }
        (_, Some(Initial::Exact | Initial::Approx), false) => {
            errors.push(E::MissingStart {
                name: name(),
                reason: "initial exact or approx",
            });
        }
        (_, Some(Initial::Calculated), true) => {
            errors.push(E::ForbiddenStart {
                name: name(),
                reason: "initial calculated",
            });
        }
        _ => {}
    }
}

fn units_and_types(md: &ModelDescription, v: &ScalarVariable, errors: &mut Vec<E>) {
    let declared = v.kind.declared_type();
    if let Some(declared) = declared.filter(|d| md.type_definitions.get(d).is_none()) {
        errors.push(E::UndeclaredType {
            name: v.name.clone(),
            declared_type: declared.to_owned(),
        });
    }
    let VariableType::Real(real) = &v.kind else {
        return;
    };
    // The unit may come from the declared type when the variable does not name one.
    let type_unit = real
        .declared_type
        .as_deref()
        .and_then(|t| md.type_definitions.get(t))
        .and_then(|t| t.real.as_ref())
        .and_then(|r| r.unit.as_deref());
    let Some(unit_name) = real.unit.as_deref().or(type_unit) else {
        return;
    };
    let Some(unit) = md.unit_definitions.get(unit_name) else {
        errors.push(E::UndeclaredUnit {
            name: v.name.clone(),
            unit: unit_name.to_owned(),
        });
        return;
    };
    let display = real.display_unit.as_deref();
    if let Some(display) = display.filter(|d| !unit.display_units.iter().any(|u| u.name == *d)) {
        errors.push(E::UndeclaredDisplayUnit {
            name: v.name.clone(),
            unit: unit_name.to_owned(),
            display_unit: display.to_owned(),
        });
    }
}

fn derivative_target(md: &ModelDescription, v: &ScalarVariable, errors: &mut Vec<E>) {
    let VariableType::Real(real) = &v.kind else {
        return;
    };
    let Some(index) = real.derivative else { return };
    let target_is_real = md
        .variable_at(index)
        .is_some_and(|t| t.base_type() == BaseType::Real);
    if !target_is_real {
        errors.push(E::InvalidDerivative {
            name: v.name.clone(),
            index,
        });
    }
}
