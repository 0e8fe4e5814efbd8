//! The consistency rules of FMI 3.0 that the XML schema does not check, as far as they
//! matter to an exporter and an importer of co-simulation FMUs.
//!
//! As for FMI 2.0, every rule reports all its violations, and each error names the
//! variable (or ModelStructure element) it is about.

use std::collections::{HashMap, HashSet};

use super::description::ModelDescription;
use super::enums::{BaseType, Causality, combination_is_legal, initial_allowed_for};
use super::structure::Unknown;
use super::variables::{Variable, VariableKind};
use crate::enums::{Initial, Variability};

/// One violated rule of FMI 3.0.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValidationError {
    #[error("fmiVersion is \"{0}\", expected \"3.0\"")]
    WrongFmiVersion(String),
    #[error(
        "the description offers no interface (ModelExchange, CoSimulation or ScheduledExecution)"
    )]
    NoInterface,
    #[error("variable \"{name}\": the name is used by another variable too")]
    DuplicateName { name: String },
    #[error(
        "variable \"{name}\": value reference {value_reference} is already used by \"{other}\" (FMI 3.0 value references are unique across all types)"
    )]
    DuplicateValueReference {
        name: String,
        other: String,
        value_reference: u32,
    },
    #[error(
        "variable \"{name}\": causality {causality} with variability {variability} is not allowed"
    )]
    IllegalCausalityVariability {
        name: String,
        causality: Causality,
        variability: Variability,
    },
    #[error(
        "variable \"{name}\": variability continuous is only allowed for Float32 and Float64, not {base_type}"
    )]
    ContinuousNonFloat { name: String, base_type: BaseType },
    #[error(
        "variable \"{name}\": initial {initial} is not allowed for causality {causality} with variability {variability}"
    )]
    IllegalInitial {
        name: String,
        initial: Initial,
        causality: Causality,
        variability: Variability,
    },
    #[error("variable \"{name}\": a start value is required ({reason})")]
    MissingStart { name: String, reason: &'static str },
    #[error("variable \"{name}\": a start value is not allowed ({reason})")]
    ForbiddenStart { name: String, reason: &'static str },
    #[error("exactly one variable must have causality independent, {count} do")]
    IndependentCount { count: usize },
    #[error(
        "variable \"{name}\": the independent variable must be Float32 or Float64, not {base_type}"
    )]
    IndependentNotFloat { name: String, base_type: BaseType },
    #[error("variable \"{name}\": unit \"{unit}\" is not declared in UnitDefinitions")]
    UndeclaredUnit { name: String, unit: String },
    #[error(
        "variable \"{name}\": displayUnit \"{display_unit}\" is not a DisplayUnit of unit \"{unit}\""
    )]
    UndeclaredDisplayUnit {
        name: String,
        unit: String,
        display_unit: String,
    },
    #[error(
        "variable \"{name}\": declaredType \"{declared_type}\" is not declared in TypeDefinitions"
    )]
    UndeclaredType { name: String, declared_type: String },
    #[error(
        "variable \"{name}\": declaredType \"{declared_type}\" is a {type_base} type, the variable is {base_type}"
    )]
    DeclaredTypeMismatch {
        name: String,
        declared_type: String,
        type_base: BaseType,
        base_type: BaseType,
    },
    #[error("variable \"{name}\": an Enumeration needs a declaredType")]
    EnumerationWithoutType { name: String },
    #[error("variable \"{name}\": start {value} is not an item of \"{declared_type}\"")]
    StartNotAnItem {
        name: String,
        value: i64,
        declared_type: String,
    },
    #[error("variable \"{name}\": {attribute}={value_reference} does not refer to {expected}")]
    InvalidReference {
        name: String,
        attribute: &'static str,
        value_reference: u32,
        expected: &'static str,
    },
    #[error("variable \"{name}\": a Dimension needs exactly one of start and valueReference")]
    DimensionNeedsOne { name: String },
    #[error(
        "variable \"{name}\": a Dimension's valueReference {value_reference} does not refer to a structural parameter of an integer type"
    )]
    DimensionNotStructural { name: String, value_reference: u32 },
    #[error("ModelStructure {list}: value reference {value_reference} is not a variable")]
    InvalidUnknown {
        list: &'static str,
        value_reference: u32,
    },
    #[error("ModelStructure {list}: variable \"{name}\" is missing")]
    MissingUnknown { list: &'static str, name: String },
    #[error("ModelStructure {list}: variable \"{name}\" must not be listed")]
    UnexpectedUnknown { list: &'static str, name: String },
    #[error("ModelStructure {list}: variable \"{name}\" is listed twice")]
    RepeatedUnknown { list: &'static str, name: String },
    #[error(
        "ModelStructure {list}: variable \"{name}\" depends on value reference {dependency}, which is not a variable"
    )]
    InvalidDependency {
        list: &'static str,
        name: String,
        dependency: u32,
    },
    #[error(
        "ModelStructure {list}: variable \"{name}\" has {kinds} dependenciesKind entries for {dependencies} dependencies"
    )]
    DependenciesKindMismatch {
        list: &'static str,
        name: String,
        dependencies: usize,
        kinds: usize,
    },
}

use ValidationError as E;

impl ModelDescription {
    /// Checks the description against the rules of FMI 3.0; `Err` lists every violation.
    ///
    /// Rules: fmiVersion "3.0" and at least one interface (section 2.4.1); unique names
    /// and value references unique across all variables (section 2.4.7); exactly one
    /// independent variable, of a float type; legal causality/variability combinations
    /// and `initial` values, start values present or absent as they require, continuous
    /// only for floats (the tables of section 2.4.7.4); `unit`, `displayUnit` and
    /// `declaredType` declared, and of the variable's type (sections 2.4.4 to 2.4.6);
    /// an Enumeration's start values are items of its type; `derivative`, `previous` and
    /// `clocks` refer to variables of the right kind; each `<Dimension>` has a size or
    /// the value reference of a structural parameter (section 2.4.7.7); ModelStructure
    /// (section 2.4.8): every output listed once as `<Output>`, the expected
    /// `<InitialUnknown>`s, `<ContinuousStateDerivative>`s with `derivative`, and every
    /// dependency an existing variable with a `dependenciesKind` per dependency.
    pub fn validate(&self) -> Result<(), Vec<ValidationError>> {
        let mut errors = Vec::new();
        if self.fmi_version != "3.0" {
            errors.push(E::WrongFmiVersion(self.fmi_version.clone()));
        }
        if self.model_exchange.is_none()
            && self.co_simulation.is_none()
            && self.scheduled_execution.is_none()
        {
            errors.push(E::NoInterface);
        }
        let by_vr = unique_names_and_value_references(self, &mut errors);
        independent(self, &mut errors);
        for v in self.variables() {
            if causality_variability(v, &mut errors) {
                initial_and_start(v, &mut errors);
            }
            units_and_types(self, v, &mut errors);
            references(v, &by_vr, &mut errors);
        }
        structure(self, &by_vr, &mut errors);
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }
}

fn unique_names_and_value_references<'a>(
    md: &'a ModelDescription,
    errors: &mut Vec<E>,
) -> HashMap<u32, &'a Variable> {
    let mut names = HashSet::new();
    let mut by_vr: HashMap<u32, &Variable> = HashMap::new();
    for v in md.variables() {
        if !names.insert(v.name.as_str()) {
            errors.push(E::DuplicateName {
                name: v.name.clone(),
            });
        }
        if let Some(other) = by_vr.get(&v.value_reference) {
            errors.push(E::DuplicateValueReference {
                name: v.name.clone(),
                other: other.name.clone(),
                value_reference: v.value_reference,
            });
        } else {
            by_vr.insert(v.value_reference, v);
        }
    }
    by_vr
}

fn independent(md: &ModelDescription, errors: &mut Vec<E>) {
    let independents: Vec<&Variable> = md
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .collect();
    if independents.len() != 1 {
        errors.push(E::IndependentCount {
            count: independents.len(),
        });
    }
    for v in independents
        .into_iter()
        .filter(|v| !v.base_type().is_float())
    {
        errors.push(E::IndependentNotFloat {
            name: v.name.clone(),
            base_type: v.base_type(),
        });
    }
}

/// Reports an illegal combination; returns whether the initial/start checks make sense.
fn causality_variability(v: &Variable, errors: &mut Vec<E>) -> bool {
    let variability = v.variability();
    if variability == Variability::Continuous && !v.base_type().is_float() {
        errors.push(E::ContinuousNonFloat {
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

fn initial_and_start(v: &Variable, errors: &mut Vec<E>) {
    if v.base_type() == BaseType::Clock {
        if v.has_start() {
            errors.push(E::ForbiddenStart {
                name: v.name.clone(),
                reason: "a Clock has no start value",
            });
        }
        return;
    }
    let variability = v.variability();
    let allowed = initial_allowed_for(v.causality, variability);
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
        (Causality::Independent, _, true) => errors.push(E::ForbiddenStart {
            name: name(),
            reason: "causality independent",
        }),
        (Causality::Input, _, false) => errors.push(E::MissingStart {
            name: name(),
            reason: "causality input",
        }),
        (Causality::StructuralParameter, _, false) => errors.push(E::MissingStart {
            name: name(),
            reason: "causality structuralParameter",
        }),
        (_, Some(Initial::Exact | Initial::Approx), false) => errors.push(E::MissingStart {
            name: name(),
            reason: "initial exact or approx",
        }),
        (_, Some(Initial::Calculated), true) => errors.push(E::ForbiddenStart {
            name: name(),
            reason: "initial calculated",
        }),
        _ => {}
    }
}

fn units_and_types(md: &ModelDescription, v: &Variable, errors: &mut Vec<E>) {
    let declared = v
        .declared_type
        .as_deref()
        .map(|d| (d, md.type_definitions.get(d)));
    match declared {
        Some((d, None)) => errors.push(E::UndeclaredType {
            name: v.name.clone(),
            declared_type: d.to_owned(),
        }),
        Some((d, Some(t))) if t.kind.base_type() != v.base_type() => {
            errors.push(E::DeclaredTypeMismatch {
                name: v.name.clone(),
                declared_type: d.to_owned(),
                type_base: t.kind.base_type(),
                base_type: v.base_type(),
            });
        }
        _ => {}
    }
    let declared_type = declared.and_then(|(_, t)| t);
    if let VariableKind::Enumeration(e) = &v.kind {
        match (&v.declared_type, declared_type.and_then(|t| t.kind.items())) {
            (None, _) => errors.push(E::EnumerationWithoutType {
                name: v.name.clone(),
            }),
            (Some(d), Some(items)) => {
                for &value in e
                    .start
                    .iter()
                    .filter(|s| !items.iter().any(|i| i.value == **s))
                {
                    errors.push(E::StartNotAnItem {
                        name: v.name.clone(),
                        value,
                        declared_type: d.clone(),
                    });
                }
            }
            _ => {}
        }
    }
    let (unit, display_unit) = match &v.kind {
        VariableKind::Float32(f) => (f.unit.as_deref(), f.display_unit.as_deref()),
        VariableKind::Float64(f) => (f.unit.as_deref(), f.display_unit.as_deref()),
        _ => return,
    };
    // The unit may come from the declared type when the variable does not name one.
    let Some(unit_name) = unit.or(declared_type.and_then(|t| t.kind.unit())) else {
        return;
    };
    let Some(unit) = md.unit_definitions.get(unit_name) else {
        errors.push(E::UndeclaredUnit {
            name: v.name.clone(),
            unit: unit_name.to_owned(),
        });
        return;
    };
    let display_units = display_unit
        .into_iter()
        .chain(v.aliases.iter().filter_map(|a| a.display_unit.as_deref()));
    for display in display_units.filter(|d| !unit.display_units.iter().any(|u| u.name == *d)) {
        errors.push(E::UndeclaredDisplayUnit {
            name: v.name.clone(),
            unit: unit_name.to_owned(),
            display_unit: display.to_owned(),
        });
    }
}

fn references(v: &Variable, by_vr: &HashMap<u32, &Variable>, errors: &mut Vec<E>) {
    let mut check = |attribute, value_reference, expected, ok: &dyn Fn(&Variable) -> bool| {
        if !by_vr.get(&value_reference).is_some_and(|t| ok(t)) {
            errors.push(E::InvalidReference {
                name: v.name.clone(),
                attribute,
                value_reference,
                expected,
            });
        }
    };
    let derivative = match &v.kind {
        VariableKind::Float32(f) => f.derivative,
        VariableKind::Float64(f) => f.derivative,
        _ => None,
    };
    if let Some(vr) = derivative {
        check("derivative", vr, "a Float32 or Float64 variable", &|t| {
            t.base_type().is_float()
        });
    }
    if let Some(vr) = v.previous {
        let base = v.base_type();
        check("previous", vr, "a variable of the same type", &|t| {
            t.base_type() == base
        });
    }
    for &vr in &v.clocks {
        check("clocks", vr, "a Clock variable", &|t| {
            t.base_type() == BaseType::Clock
        });
    }
    for d in &v.dimensions {
        match (d.start, d.value_reference) {
            (Some(_), None) => {}
            (None, Some(vr)) => {
                let structural = by_vr.get(&vr).is_some_and(|t| {
                    t.causality == Causality::StructuralParameter
                        && t.base_type().is_integer()
                        && t.dimensions.is_empty()
                });
                if !structural {
                    errors.push(E::DimensionNotStructural {
                        name: v.name.clone(),
                        value_reference: vr,
                    });
                }
            }
            _ => errors.push(E::DimensionNeedsOne {
                name: v.name.clone(),
            }),
        }
    }
}

fn structure(md: &ModelDescription, by_vr: &HashMap<u32, &Variable>, errors: &mut Vec<E>) {
    let ms = &md.model_structure;
    let outputs: Vec<u32> = md
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    compare(by_vr, "Output", &ms.outputs, Some(&outputs), errors);

    let has_derivative = |v: &Variable| match &v.kind {
        VariableKind::Float32(f) => f.derivative.is_some(),
        VariableKind::Float64(f) => f.derivative.is_some(),
        _ => false,
    };
    for u in &ms.continuous_state_derivatives {
        if let Some(v) = by_vr.get(&u.value_reference).filter(|v| !has_derivative(v)) {
            errors.push(E::UnexpectedUnknown {
                list: "ContinuousStateDerivative",
                name: v.name.clone(),
            });
        }
    }
    compare(
        by_vr,
        "ContinuousStateDerivative",
        &ms.continuous_state_derivatives,
        None,
        errors,
    );

    // Outputs and calculated parameters that are not exact, and the states and their
    // derivatives that are not (FMI 3.0 section 2.4.8, InitialUnknown).
    let not_exact =
        |v: &Variable| matches!(v.initial(), Some(Initial::Approx | Initial::Calculated));
    let mut initial: Vec<u32> = Vec::new();
    for v in md.variables() {
        let output = v.causality == Causality::Output && not_exact(v) && v.clocks.is_empty();
        if output || v.causality == Causality::CalculatedParameter {
            initial.push(v.value_reference);
        }
    }
    for u in &ms.continuous_state_derivatives {
        let Some(derivative) = by_vr.get(&u.value_reference) else {
            continue;
        };
        let state = match &derivative.kind {
            VariableKind::Float32(f) => f.derivative,
            VariableKind::Float64(f) => f.derivative,
            _ => None,
        };
        let state = state.and_then(|vr| by_vr.get(&vr));
        for v in std::iter::once(*derivative).chain(state.copied()) {
            if not_exact(v) && !initial.contains(&v.value_reference) {
                initial.push(v.value_reference);
            }
        }
    }
    compare(
        by_vr,
        "InitialUnknown",
        &ms.initial_unknowns,
        Some(&initial),
        errors,
    );
    compare(by_vr, "ClockedState", &ms.clocked_states, None, errors);
    compare(by_vr, "EventIndicator", &ms.event_indicators, None, errors);
}

/// Reports unknown value references, repeats, dependency errors and, with `expected`,
/// missing and unexpected entries.
fn compare(
    by_vr: &HashMap<u32, &Variable>,
    list: &'static str,
    unknowns: &[Unknown],
    expected: Option<&[u32]>,
    errors: &mut Vec<E>,
) {
    let mut seen = HashSet::new();
    for u in unknowns {
        let Some(v) = by_vr.get(&u.value_reference) else {
            errors.push(E::InvalidUnknown {
                list,
                value_reference: u.value_reference,
            });
            continue;
        };
        if expected.is_some_and(|e| !e.contains(&u.value_reference)) {
            errors.push(E::UnexpectedUnknown {
                list,
                name: v.name.clone(),
            });
        } else if !seen.insert(u.value_reference) {
            errors.push(E::RepeatedUnknown {
                list,
                name: v.name.clone(),
            });
        }
        let deps = u.dependencies.as_deref().unwrap_or(&[]);
        for &dependency in deps.iter().filter(|d| !by_vr.contains_key(d)) {
            errors.push(E::InvalidDependency {
                list,
                name: v.name.clone(),
                dependency,
            });
        }
        if let Some(kinds) = u
            .dependencies_kind
            .as_deref()
            .filter(|k| k.len() != deps.len())
        {
            errors.push(E::DependenciesKindMismatch {
                list,
                name: v.name.clone(),
                dependencies: deps.len(),
                kinds: kinds.len(),
            });
        }
    }
    for vr in expected.unwrap_or(&[]) {
        if !unknowns.iter().any(|u| u.value_reference == *vr) {
            errors.push(E::MissingUnknown {
                list,
                name: by_vr.get(vr).map(|v| v.name.clone()).unwrap_or_default(),
            });
        }
    }
}
