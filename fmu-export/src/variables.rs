//! The static variable table: the modelDescription and the runtime set/get rules are
//! derived from it. Models write it through [`variables!`](crate::variables), which
//! gives each entry its accessors as well.
//!
//! The builders are `const fn`, so a table is a `const` slice, and a builder used on the
//! wrong type (e.g. `.unit()` on an Integer) fails at compile time.

use model_description::enumeration::EnumType;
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
        /// Physical quantity (`Length`, `Force`, ...), which GUI tools show and group by.
        quantity: Option<&'static str>,
        /// The unit GUI tools show values in by default (e.g. `um` for errors); one of the
        /// unit's [`UnitDef::display`] units.
        display_unit: Option<&'static str>,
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
    /// Set and read through `fmi2SetInteger`/`fmi2GetInteger` as the item's value; only
    /// the values of the type's items are legal.
    Enumeration {
        declared_type: &'static EnumType,
        start: Option<i32>,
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
            quantity: None,
            display_unit: None,
        };
        Self::new(name, vr, causality, variability, kind)
    }

    /// An Enumeration variable of type `ty`, without start.
    pub const fn enumeration(
        name: &'static str,
        vr: u32,
        causality: Causality,
        variability: Variability,
        ty: &'static EnumType,
    ) -> Self {
        let kind = VarKind::Enumeration {
            declared_type: ty,
            start: None,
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

    /// Start of an Enumeration: the item of that name (a missing one fails to compile).
    pub const fn start_item(mut self, item: &str) -> Self {
        match &mut self.kind {
            VarKind::Enumeration {
                declared_type,
                start,
            } => *start = Some(declared_type.value(item)),
            _ => panic!("start_item is for Enumeration variables"),
        }
        self
    }

    /// Start of an Enumeration: the item of that value (one out of range fails to
    /// compile in a `const`).
    pub const fn start_value(mut self, value: i32) -> Self {
        match &mut self.kind {
            VarKind::Enumeration {
                declared_type,
                start,
            } => {
                if value < 1 || value as usize > declared_type.items.len() {
                    panic!("no item of the Enumeration type has this value");
                }
                *start = Some(value);
            }
            _ => panic!("start_value is for Enumeration variables"),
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

    /// Physical quantity of a Real.
    pub const fn quantity(mut self, name: &'static str) -> Self {
        match &mut self.kind {
            VarKind::Real { quantity, .. } => *quantity = Some(name),
            _ => panic!("quantity is for Real variables"),
        }
        self
    }

    /// Display unit of a Real; it must be a display unit of its unit.
    pub const fn display_unit(mut self, name: &'static str) -> Self {
        match &mut self.kind {
            VarKind::Real { display_unit, .. } => *display_unit = Some(name),
            _ => panic!("display_unit is for Real variables"),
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
            VarKind::Enumeration { .. } => BaseType::Enumeration,
        }
    }

    /// The `fmi2Get*`/`fmi2Set*` family: Enumerations go through the Integer functions.
    pub fn access_type(&self) -> BaseType {
        match self.base_type() {
            BaseType::Enumeration => BaseType::Integer,
            b => b,
        }
    }
}

/// A unit: name, SI base-unit exponents `[kg, m, s, A, K, mol, cd, rad]` and the display
/// units GUI tools may show its values in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub exponents: [i32; 8],
    /// `(name, factor)`: value in the display unit = factor * value in this unit.
    pub display_units: &'static [(&'static str, f64)],
}

impl UnitDef {
    pub const fn new(name: &'static str, exponents: [i32; 8]) -> Self {
        UnitDef {
            name,
            exponents,
            display_units: &[],
        }
    }

    /// The same unit with these display units.
    pub const fn display(mut self, units: &'static [(&'static str, f64)]) -> Self {
        self.display_units = units;
        self
    }
}
