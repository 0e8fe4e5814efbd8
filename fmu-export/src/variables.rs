//! The static variable table: each variable of a model is declared once, here, and both the
//! generated modelDescription and the runtime set/get rules are derived from it.
//!
//! The builders are `const fn`, so a table is a `const` slice, and a builder used on the
//! wrong type (e.g. `.unit()` on an Integer) fails at compile time.

use model_description::{BaseType, Causality, Initial, Variability};

/// One variable of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// `None`: the standard's default for causality/variability.
    pub initial: Option<Initial>,
    pub kind: VarKind,
    /// For outputs: the names of the inputs the output depends on *directly* (written as
    /// the `dependencies` of its `<Outputs>` entry; empty means "none").
    pub depends_on: &'static [&'static str],
}

/// Base type with its type-specific attributes; `start` is the value written to the
/// description and applied to parameters and inputs at instantiation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VarKind {
    Real {
        start: Option<f64>,
        unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        nominal: Option<f64>,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    String {
        start: Option<&'static str>,
    },
}

impl Variable {
    const fn new(
        name: &'static str,
        vr: u32,
        causality: Causality,
        variability: Variability,
        kind: VarKind,
    ) -> Self {
        Variable {
            name,
            value_reference: vr,
            description: "",
            causality,
            variability,
            initial: None,
            kind,
            depends_on: &[],
        }
    }

    /// A Real variable without start, unit or bounds.
    pub const fn real(
        name: &'static str,
        vr: u32,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        let kind = VarKind::Real {
            start: None,
            unit: None,
            min: None,
            max: None,
            nominal: None,
        };
        Self::new(name, vr, causality, variability, kind)
    }

    pub const fn integer(
        name: &'static str,
        vr: u32,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        Self::new(
            name,
            vr,
            causality,
            variability,
            VarKind::Integer {
                start: None,
                min: None,
                max: None,
            },
        )
    }

    pub const fn boolean(
        name: &'static str,
        vr: u32,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        Self::new(
            name,
            vr,
            causality,
            variability,
            VarKind::Boolean { start: None },
        )
    }

    pub const fn string(
        name: &'static str,
        vr: u32,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        Self::new(
            name,
            vr,
            causality,
            variability,
            VarKind::String { start: None },
        )
    }

    pub const fn describe(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    pub const fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    pub const fn depends_on(mut self, inputs: &'static [&'static str]) -> Self {
        self.depends_on = inputs;
        self
    }

    /// Start value of a Real.
    pub const fn start(mut self, value: f64) -> Self {
        match &mut self.kind {
            VarKind::Real { start, .. } => *start = Some(value),
            _ => panic!("start(f64) is for Real variables"),
        }
        self
    }

    pub const fn start_integer(mut self, value: i32) -> Self {
        match &mut self.kind {
            VarKind::Integer { start, .. } => *start = Some(value),
            _ => panic!("start_integer is for Integer variables"),
        }
        self
    }

    pub const fn start_boolean(mut self, value: bool) -> Self {
        match &mut self.kind {
            VarKind::Boolean { start } => *start = Some(value),
            _ => panic!("start_boolean is for Boolean variables"),
        }
        self
    }

    pub const fn start_string(mut self, value: &'static str) -> Self {
        match &mut self.kind {
            VarKind::String { start } => *start = Some(value),
            _ => panic!("start_string is for String variables"),
        }
        self
    }

    /// Unit of a Real; it must be declared in the model's units.
    pub const fn unit(mut self, name: &'static str) -> Self {
        match &mut self.kind {
            VarKind::Real { unit, .. } => *unit = Some(name),
            _ => panic!("unit is for Real variables"),
        }
        self
    }

    /// Inclusive bounds of a Real; values set outside them are rejected.
    pub const fn range(mut self, lo: f64, hi: f64) -> Self {
        match &mut self.kind {
            VarKind::Real { min, max, .. } => {
                *min = Some(lo);
                *max = Some(hi);
            }
            _ => panic!("range is for Real variables"),
        }
        self
    }

    /// Lower bound of a Real.
    pub const fn min(mut self, lo: f64) -> Self {
        match &mut self.kind {
            VarKind::Real { min, .. } => *min = Some(lo),
            _ => panic!("min is for Real variables"),
        }
        self
    }

    pub const fn nominal(mut self, value: f64) -> Self {
        match &mut self.kind {
            VarKind::Real { nominal, .. } => *nominal = Some(value),
            _ => panic!("nominal is for Real variables"),
        }
        self
    }

    /// Inclusive bounds of an Integer.
    pub const fn integer_range(mut self, lo: i32, hi: i32) -> Self {
        match &mut self.kind {
            VarKind::Integer { min, max, .. } => {
                *min = Some(lo);
                *max = Some(hi);
            }
            _ => panic!("integer_range is for Integer variables"),
        }
        self
    }

    pub fn base_type(&self) -> BaseType {
        match self.kind {
            VarKind::Real { .. } => BaseType::Real,
            VarKind::Integer { .. } => BaseType::Integer,
            VarKind::Boolean { .. } => BaseType::Boolean,
            VarKind::String { .. } => BaseType::String,
        }
    }
}

/// A unit: name and SI base-unit exponents `[kg, m, s, A, K, mol, cd, rad]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub exponents: [i32; 8],
}

impl UnitDef {
    pub const fn new(name: &'static str, exponents: [i32; 8]) -> Self {
        UnitDef { name, exponents }
    }
}

/// Finds the variable of a base type by value reference.
pub fn find(table: &'static [Variable], base: BaseType, vr: u32) -> Option<&'static Variable> {
    table
        .iter()
        .find(|v| v.value_reference == vr && v.base_type() == base)
}
