//! Rules about `<ModelStructure>`: which variables each list must hold, in which order, and
//! that dependency indices point at variables (FMI 2.0 section 2.2.8).

use std::collections::HashSet;

use super::ValidationError as E;
use crate::description::ModelDescription;
use crate::enums::{Causality, Initial};
use crate::structure::UnknownList;
use crate::variables::VariableType;

pub(super) fn check(md: &ModelDescription, errors: &mut Vec<E>) {
    let ms = &md.model_structure;
    let expected_outputs = indices_where(md, |_, v| v.causality == Causality::Output);
    compare(md, "Outputs", &ms.outputs, &expected_outputs, true, errors);

    let derivatives = derivative_indices(md);
    compare(
        md,
        "Derivatives",
        &ms.derivatives,
        &derivatives,
        false,
        errors,
    );

    let states: HashSet<u32> = md
        .variables()
        .iter()
        .filter_map(|v| match &v.kind {
            VariableType::Real(r) => r.derivative,
            _ => None,
        })
        .collect();
    let derivative_set: HashSet<u32> = derivatives.iter().copied().collect();
    let expected_initial = indices_where(md, |index, v| {
        let not_exact = matches!(v.initial(), Some(Initial::Approx | Initial::Calculated));
        let is_state = states.contains(&index) || derivative_set.contains(&index);
        v.causality == Causality::CalculatedParameter
            || (v.causality == Causality::Output && not_exact)
            || (is_state && not_exact)
    });
    compare(
        md,
        "InitialUnknowns",
        &ms.initial_unknowns,
        &expected_initial,
        true,
        errors,
    );

    for (list_name, list) in [
        ("Outputs", &ms.outputs),
        ("Derivatives", &ms.derivatives),
        ("InitialUnknowns", &ms.initial_unknowns),
    ] {
        dependencies(md, list_name, list, errors);
    }
}

/// 1-based indices of the variables satisfying `pred`, ascending.
fn indices_where(
    md: &ModelDescription,
    mut pred: impl FnMut(u32, &crate::ScalarVariable) -> bool,
) -> Vec<u32> {
    (1..)
        .zip(md.variables())
        .filter(|(i, v)| pred(*i, v))
        .map(|(i, _)| i)
        .collect()
}

/// Indices of the Real variables that are a derivative of another one.
fn derivative_indices(md: &ModelDescription) -> Vec<u32> {
    indices_where(
        md,
        |_, v| matches!(&v.kind, VariableType::Real(r) if r.derivative.is_some()),
    )
}

/// Reports invalid, missing, unexpected and (if `ascending`) out-of-order entries.
fn compare(
    md: &ModelDescription,
    list_name: &'static str,
    list: &UnknownList,
    expected: &[u32],
    ascending: bool,
    errors: &mut Vec<E>,
) {
    let name_of = |i: u32| {
        md.variable_at(i)
            .map(|v| v.name.clone())
            .unwrap_or_default()
    };
    let listed = list.indices();
    let mut previous = 0;
    let mut seen = HashSet::new();
    for &index in &listed {
        if md.variable_at(index).is_none() {
            errors.push(E::InvalidIndex {
                list: list_name,
                index,
            });
            continue;
        }
        if !expected.contains(&index) {
            errors.push(E::UnexpectedUnknown {
                list: list_name,
                name: name_of(index),
                index,
            });
        } else if !seen.insert(index) || (ascending && index < previous) {
            errors.push(E::UnknownOutOfOrder {
                list: list_name,
                name: name_of(index),
                index,
            });
        }
        previous = previous.max(index);
    }
    for &index in expected {
        if !listed.contains(&index) {
            errors.push(E::MissingUnknown {
                list: list_name,
                name: name_of(index),
                index,
            });
        }
    }
}

fn dependencies(
    md: &ModelDescription,
    list_name: &'static str,
    list: &UnknownList,
    errors: &mut Vec<E>,
) {
    for unknown in &list.unknowns {
        let Some(var) = md.variable_at(unknown.index) else {
            continue;
        };
        let deps = unknown.dependencies.as_deref().unwrap_or(&[]);
        for &dependency in deps {
            if md.variable_at(dependency).is_none() {
                errors.push(E::InvalidDependency {
                    list: list_name,
                    name: var.name.clone(),
                    dependency,
                });
            }
        }
        let kinds = unknown.dependencies_kind.as_deref();
        if let Some(kinds) = kinds.filter(|k| k.len() != deps.len()) {
            errors.push(E::DependenciesKindMismatch {
                list: list_name,
                name: var.name.clone(),
                dependencies: deps.len(),
                kinds: kinds.len(),
            });
        }
    }
}
