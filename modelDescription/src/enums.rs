//! The attribute enumerations of FMI 2.0 (section 2.2.7) and their defaults.
//!
//! Defaults live here, next to the variants, so that readers of a parsed description and
//! the validator agree on what an absent attribute means.

use serde::{Deserialize, Serialize};

/// `causality` of a ScalarVariable. The standard's default is `local`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    #[default]
    Local,
    Independent,
}

/// `variability` of a ScalarVariable. The standard's default is `continuous`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    #[default]
    Continuous,
}

/// `initial` of a ScalarVariable. It has no single default: see [`Initial::default_for`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    /// The `initial` the standard implies when the attribute is absent (FMI 2.0 section
    /// 2.2.7, second table), or `None` where `initial` must not be given at all (inputs,
    /// the independent variable) or the combination itself is illegal.
    pub fn default_for(causality: Causality, variability: Variability) -> Option<Initial> {
        Self::allowed_for(causality, variability).first().copied()
    }

    /// The legal values of `initial` for a causality/variability combination, default first.
    /// An empty slice means `initial` must not be provided.
    pub fn allowed_for(causality: Causality, variability: Variability) -> &'static [Initial] {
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
            (C::Input | C::Independent, _) => &[],
            (C::Parameter, _) => A,
            (C::CalculatedParameter, _) => B,
            (C::Output | C::Local, V::Constant) => A,
            (C::Output | C::Local, _) => CC,
        }
    }
}

/// Whether a causality/variability pair is one of the legal combinations of the FMI 2.0
/// table in section 2.2.7 (cases (a) to (e) there are the illegal ones).
pub fn combination_is_legal(causality: Causality, variability: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    match causality {
        C::Parameter | C::CalculatedParameter => matches!(variability, V::Fixed | V::Tunable),
        C::Input => matches!(variability, V::Discrete | V::Continuous),
        C::Output => matches!(variability, V::Constant | V::Discrete | V::Continuous),
        C::Local => true,
        C::Independent => variability == V::Continuous,
    }
}

/// `variableNamingConvention` of the description. The standard's default is `flat`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum VariableNamingConvention {
    #[default]
    Flat,
    Structured,
}

/// One entry of `dependenciesKind` in the ModelStructure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum DependencyKind {
    Dependent,
    Constant,
    Fixed,
    Tunable,
    Discrete,
}

/// The base type of a variable: value references are unique per base type, and the
/// `fmi2Get*`/`fmi2Set*` function families are split by it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl std::fmt::Display for BaseType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

macro_rules! display_as_xml {
    ($($t:ty),*) => {$(
        impl std::fmt::Display for $t {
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
    )*};
}
display_as_xml!(Causality, Variability, Initial, DependencyKind);
