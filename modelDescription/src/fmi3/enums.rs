//! The attribute enumerations that FMI 3.0 spells differently from FMI 2.0: `causality`
//! gains `structuralParameter`, and the base types are the fifteen variable elements.
//! `variability`, `initial` and `dependenciesKind` are spelled as in FMI 2.0 and reused.

use serde::{Deserialize, Serialize};

use crate::enums::{Initial, Variability};

/// `causality` of a variable (FMI 3.0 section 2.4.7.4). The standard's default is `local`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    /// A parameter that changes the structure (the size of arrays); set in configuration
    /// mode only.
    StructuralParameter,
    Input,
    Output,
    #[default]
    Local,
    Independent,
}

/// The element of a variable: which `fmi3Get*`/`fmi3Set*` family reads and writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BaseType {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
    Clock,
}

impl BaseType {
    pub fn is_float(self) -> bool {
        matches!(self, BaseType::Float32 | BaseType::Float64)
    }

    /// The eight integer types (not Enumeration, which has its own type definition).
    pub fn is_integer(self) -> bool {
        use BaseType as B;
        matches!(
            self,
            B::Int8 | B::UInt8 | B::Int16 | B::UInt16 | B::Int32 | B::UInt32 | B::Int64 | B::UInt64
        )
    }
}

impl std::fmt::Display for BaseType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

/// `intervalVariability` of a clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum IntervalVariability {
    Constant,
    Fixed,
    Tunable,
    Changing,
    Countdown,
    Triggered,
}

/// Whether a causality/variability pair is legal (the table of FMI 3.0 section 2.4.7.4):
/// parameters of all three kinds are fixed or tunable, inputs discrete or continuous,
/// outputs constant, discrete or continuous, the independent variable continuous.
pub fn combination_is_legal(causality: Causality, variability: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    match causality {
        C::Parameter | C::CalculatedParameter | C::StructuralParameter => {
            matches!(variability, V::Fixed | V::Tunable)
        }
        C::Input => matches!(variability, V::Discrete | V::Continuous),
        C::Output => matches!(variability, V::Constant | V::Discrete | V::Continuous),
        C::Local => true,
        C::Independent => variability == V::Continuous,
    }
}

/// The legal values of `initial` for a causality/variability combination, default first
/// (the second table of FMI 3.0 section 2.4.7.4). Empty: `initial` must not be given (the
/// independent variable, illegal combinations). Unlike FMI 2.0, an input's `initial` is
/// `exact`.
pub fn initial_allowed_for(causality: Causality, variability: Variability) -> &'static [Initial] {
    use Causality as C;
    use Initial::{Approx, Calculated, Exact};
    use Variability as V;
    const A: &[Initial] = &[Exact];
    const B: &[Initial] = &[Calculated, Approx];
    const CC: &[Initial] = &[Calculated, Exact, Approx];
    if !combination_is_legal(causality, variability) {
        return &[];
    }
    match (causality, variability) {
        (C::Independent, _) => &[],
        (C::Parameter | C::StructuralParameter | C::Input, _) => A,
        (C::CalculatedParameter, _) => B,
        (C::Output | C::Local, V::Constant) => A,
        (C::Local, V::Fixed | V::Tunable) => B,
        (C::Output | C::Local, _) => CC,
    }
}

/// The `initial` an absent attribute means, `None` where none applies.
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    initial_allowed_for(causality, variability).first().copied()
}

impl std::fmt::Display for Causality {
    /// Writes the value as it is spelled in the XML (camelCase).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = format!("{self:?}");
        let mut chars = s.chars();
        if let Some(first) = chars.next() {
            write!(f, "{}{}", first.to_ascii_lowercase(), chars.as_str())?;
        }
        Ok(())
    }
}
