//! One declaration per variable: [`variables!`](crate::variables) turns a list of
//! declarations into the value-reference constants, the variable table (from which the
//! modelDescription is generated) and, in the same order, how each variable reaches the
//! model ([`Access`]), so that no value reference, table entry or get/set arm is written
//! twice. [`enumeration!`](model_description::enumeration!) makes a Rust enum an Enumeration type.
//!
//! The declarations say what a variable *is* (base type, causality, variability, start,
//! unit, bounds) and not how FMI 2.0 transports it, so that another version of the
//! standard can be generated from the same list.

use crate::variables::Variable;

/// The variables of a model: the table in `<ModelVariables>` order and, position for
/// position, each one's accessors. Written by [`variables!`](crate::variables), which
/// keeps the two in step; the layer finds a variable's position from its value
/// reference and calls the accessor there.
pub trait Variables: Sized + 'static {
    /// The variable table.
    const VARIABLES: &'static [Variable];
    /// `ACCESS[i]` reads and writes `VARIABLES[i]`.
    const ACCESS: &'static [Access<Self>];
}

/// The result of a setter: `Err` refuses a value (the model must then be unchanged).
pub type SetResult = Result<(), String>;

/// How the layer reads and writes one variable of a model `M`, per base type (an
/// Enumeration travels as its item's value). A getter cannot fail: values are read
/// from the model's state or computed from it. `set: None` is a variable that is only
/// read (an output, a local computed from the state).
pub enum Access<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64) -> SetResult>,
    },
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32) -> SetResult>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool) -> SetResult>,
    },
    String {
        get: fn(&M) -> String,
        set: Option<fn(&mut M, &str) -> SetResult>,
    },
}

impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Access<M> {}

impl<M> std::fmt::Debug for Access<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (base, settable) = match self {
            Access::Real { set, .. } => ("Real", set.is_some()),
            Access::Integer { set, .. } => ("Integer", set.is_some()),
            Access::Boolean { set, .. } => ("Boolean", set.is_some()),
            Access::String { set, .. } => ("String", set.is_some()),
        };
        f.debug_struct("Access")
            .field("base", &base)
            .field("settable", &settable)
            .finish()
    }
}

impl<M> Access<M> {
    /// Whether the variable has a setter.
    pub fn has_setter(&self) -> bool {
        match self {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
            Access::String { set, .. } => set.is_some(),
        }
    }
}

/// Declares a model's variables once each: every declaration gives the variable's
/// value-reference constant (in the module named after `mod`), its table entry and its
/// accessors, and the macro implements [`Variables`] for the model.
///
/// A declaration is `CONST: Base("name", value_reference, Causality, Variability)`
/// followed by the attributes of [`Variable`]'s builder (`.start(..)`, `.unit(..)`,
/// `.range(..)`, `.describe(..)`, ...), then `=>` and where the value lives: a field
/// path of the model (`=> params.gain;`, read and written), or
/// `=> get(|m| ..);` for a value computed from the model (read only), or
/// `=> get(|m| ..), set(|m, v| ..);` with a setter returning `Result<(), String>`.
/// `Base` is `Real` (a field of type `f64`), `Integer` (`i32`), `Boolean` (`bool`),
/// `String` (`String`) or `Enumeration<E>` (`E` an [`Enumeration`](crate::Enumeration); its `.start` takes
/// an item of `E`). Start values are applied at instantiation and reset by the layer
/// through the setters.
///
/// ```
/// use serde::{Deserialize, Serialize};
///
/// #[derive(Debug, Clone, Default, Serialize, Deserialize)]
/// pub struct Lag { k: f64, x0: f64, x: f64, n: i32 }
///
/// fmu_export::variables! {
///     model Lag;
///     mod vr;
///     K: Real("k", 0, Parameter, Fixed).start(2.0).describe("Gain") => k;
///     X0: Real("x0", 1, Parameter, Fixed).start(0.0)
///         => get(|m| m.x0), set(|m, v| { (m.x0, m.x) = (v, v); Ok(()) });
///     X: Real("x", 2, Output, Continuous) => x;
///     N: Integer("n", 0, Parameter, Fixed).start(3).range(1, 10) => n;
/// }
///
/// use fmu_export::{Access, Variables};
/// assert_eq!((vr::K, vr::X, vr::N), (0, 2, 0));
/// assert_eq!(Lag::VARIABLES[3].name, "n");
/// let Access::Real { get, set: Some(set) } = Lag::ACCESS[1] else { panic!() };
/// let mut lag = Lag::default();
/// set(&mut lag, 4.0).unwrap();
/// assert_eq!((get(&lag), lag.x), (4.0, 4.0));
/// ```
#[macro_export]
macro_rules! variables {
    (model $model:ty; mod $vr:ident; $($declarations:tt)*) => {
        $crate::variables!(@next ($model) $vr [] [] []; $($declarations)*);
    };
    (@next ($model:ty) $vr:ident [$($c:tt)*] [$($t:tt)*] [$($a:tt)*];) => {
        /// Value references, each named after its variable's declaration.
        #[allow(dead_code)]
        pub mod $vr {
            $($c)*
        }

        impl $crate::Variables for $model {
            const VARIABLES: &'static [$crate::Variable] = &[$($t)*];
            const ACCESS: &'static [$crate::Access<Self>] = &[$($a)*];
        }
    };
    (@next ($model:ty) $vr:ident [$($c:tt)*] [$($t:tt)*] [$($a:tt)*];
        $(#[$meta:meta])*
        $konst:ident : $base:ident $(<$ety:ty>)?
            ($name:literal, $vref:literal, $causality:ident, $variability:ident $(,)?)
            $(.$method:ident($($arg:tt)*))*
        => get($get:expr) $(, set($set:expr))? ;
        $($rest:tt)*
    ) => {
        $crate::variables!(@next ($model) $vr
            [$($c)* $(#[$meta])* pub const $konst: u32 = $vref;]
            [$($t)* $crate::__variable!($base $(<$ety>)?; ($name, $vref, $causality, $variability); $(.$method($($arg)*))*),]
            [$($a)* $crate::__access!(($model) $base $(<$ety>)?; get($get) $(set($set))?),]
            ; $($rest)*);
    };
    (@next ($model:ty) $vr:ident [$($c:tt)*] [$($t:tt)*] [$($a:tt)*];
        $(#[$meta:meta])*
        $konst:ident : $base:ident $(<$ety:ty>)?
            ($name:literal, $vref:literal, $causality:ident, $variability:ident $(,)?)
            $(.$method:ident($($arg:tt)*))*
        => $($field:ident).+ ;
        $($rest:tt)*
    ) => {
        $crate::variables!(@next ($model) $vr
            [$($c)* $(#[$meta])* pub const $konst: u32 = $vref;]
            [$($t)* $crate::__variable!($base $(<$ety>)?; ($name, $vref, $causality, $variability); $(.$method($($arg)*))*),]
            [$($a)* $crate::__access!(($model) $base $(<$ety>)?; field($($field).+)),]
            ; $($rest)*);
    };
}

/// The table entry of a declaration (see [`variables!`](crate::variables)).
#[doc(hidden)]
#[macro_export]
macro_rules! __variable {
    (Real; ($name:literal, $vr:literal, $c:ident, $v:ident); $($chain:tt)*) => {
        $crate::__chain!(Real; $crate::Variable::real($name, $vr, $crate::Causality::$c, $crate::Variability::$v); $($chain)*)
    };
    (Integer; ($name:literal, $vr:literal, $c:ident, $v:ident); $($chain:tt)*) => {
        $crate::__chain!(Integer; $crate::Variable::integer($name, $vr, $crate::Causality::$c, $crate::Variability::$v); $($chain)*)
    };
    (Boolean; ($name:literal, $vr:literal, $c:ident, $v:ident); $($chain:tt)*) => {
        $crate::__chain!(Boolean; $crate::Variable::boolean($name, $vr, $crate::Causality::$c, $crate::Variability::$v); $($chain)*)
    };
    (String; ($name:literal, $vr:literal, $c:ident, $v:ident); $($chain:tt)*) => {
        $crate::__chain!(String; $crate::Variable::string($name, $vr, $crate::Causality::$c, $crate::Variability::$v); $($chain)*)
    };
    (Enumeration<$ety:ty>; ($name:literal, $vr:literal, $c:ident, $v:ident); $($chain:tt)*) => {
        $crate::__chain!(Enumeration<$ety>; $crate::Variable::enumeration(
            $name, $vr, $crate::Causality::$c, $crate::Variability::$v,
            <$ety as $crate::Enumeration>::TYPE,
        ); $($chain)*)
    };
}

/// The builder calls of a declaration, with `.start` (and an Integer's `.range`) mapped
/// to the base type's builder.
#[doc(hidden)]
#[macro_export]
macro_rules! __chain {
    ($base:ident $(<$ety:ty>)?; $acc:expr;) => {
        $acc
    };
    (Integer; $acc:expr; .start($x:expr) $($rest:tt)*) => {
        $crate::__chain!(Integer; $acc.start_integer($x); $($rest)*)
    };
    (Integer; $acc:expr; .range($lo:expr, $hi:expr) $($rest:tt)*) => {
        $crate::__chain!(Integer; $acc.integer_range($lo, $hi); $($rest)*)
    };
    (Boolean; $acc:expr; .start($x:expr) $($rest:tt)*) => {
        $crate::__chain!(Boolean; $acc.start_boolean($x); $($rest)*)
    };
    (String; $acc:expr; .start($x:expr) $($rest:tt)*) => {
        $crate::__chain!(String; $acc.start_string($x); $($rest)*)
    };
    (Enumeration<$ety:ty>; $acc:expr; .start($x:expr) $($rest:tt)*) => {
        $crate::__chain!(Enumeration<$ety>; $acc.start_value({
            let item: $ety = $x;
            item.value()
        }); $($rest)*)
    };
    ($base:ident $(<$ety:ty>)?; $acc:expr; .$method:ident($($arg:expr),* $(,)?) $($rest:tt)*) => {
        $crate::__chain!($base $(<$ety>)?; $acc.$method($($arg),*); $($rest)*)
    };
}

/// The accessors of a declaration.
#[doc(hidden)]
#[macro_export]
macro_rules! __access {
    (($model:ty) Real; field($($f:ident).+)) => {
        $crate::Access::Real {
            get: |m: &$model| m.$($f).+,
            set: Some(|m: &mut $model, v: f64| {
                m.$($f).+ = v;
                Ok(())
            }),
        }
    };
    (($model:ty) Integer; field($($f:ident).+)) => {
        $crate::Access::Integer {
            get: |m: &$model| m.$($f).+,
            set: Some(|m: &mut $model, v: i32| {
                m.$($f).+ = v;
                Ok(())
            }),
        }
    };
    (($model:ty) Boolean; field($($f:ident).+)) => {
        $crate::Access::Boolean {
            get: |m: &$model| m.$($f).+,
            set: Some(|m: &mut $model, v: bool| {
                m.$($f).+ = v;
                Ok(())
            }),
        }
    };
    (($model:ty) String; field($($f:ident).+)) => {
        $crate::Access::String {
            get: |m: &$model| m.$($f).+.clone(),
            set: Some(|m: &mut $model, v: &str| {
                m.$($f).+ = v.to_owned();
                Ok(())
            }),
        }
    };
    (($model:ty) Enumeration<$ety:ty>; field($($f:ident).+)) => {
        $crate::Access::Integer {
            get: |m: &$model| $crate::Enumeration::value(m.$($f).+),
            set: Some(|m: &mut $model, v: i32| {
                m.$($f).+ = $crate::enum_item::<$ety>(v)?;
                Ok(())
            }),
        }
    };
    (($model:ty) Real; get($get:expr) $(set($set:expr))?) => {
        $crate::Access::Real { get: $get, set: $crate::__setter!($($set)?) }
    };
    (($model:ty) Integer; get($get:expr) $(set($set:expr))?) => {
        $crate::Access::Integer { get: $get, set: $crate::__setter!($($set)?) }
    };
    (($model:ty) Boolean; get($get:expr) $(set($set:expr))?) => {
        $crate::Access::Boolean { get: $get, set: $crate::__setter!($($set)?) }
    };
    (($model:ty) String; get($get:expr) $(set($set:expr))?) => {
        $crate::Access::String { get: $get, set: $crate::__setter!($($set)?) }
    };
    (($model:ty) Enumeration<$ety:ty>; get($get:expr) $(set($set:expr))?) => {
        $crate::Access::Integer {
            get: |m: &$model| {
                let get: fn(&$model) -> $ety = $get;
                $crate::Enumeration::value(get(m))
            },
            set: $crate::__enum_setter!(($model) $ety; $($set)?),
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __setter {
    () => {
        None
    };
    ($set:expr) => {
        Some($set)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __enum_setter {
    (($model:ty) $ety:ty;) => {
        None
    };
    (($model:ty) $ety:ty; $set:expr) => {
        Some(|m: &mut $model, v: i32| {
            let set: fn(&mut $model, $ety) -> $crate::SetResult = $set;
            set(m, $crate::enum_item::<$ety>(v)?)
        })
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Enumeration;
    use crate::variables::VarKind;

    crate::enumeration! {
        #[derive(Default)]
        pub enum Mode: "Mode" = "How it runs", what "mode" {
            #[default]
            Slow = "slow": "Carefully",
            Fast = "fast": "Quickly",
        }
    }

    #[derive(Debug, Default)]
    struct Every {
        on: bool,
        name: String,
        mode: Mode,
        other: Mode,
        n: i32,
    }

    crate::variables! {
        model Every;
        mod vr;
        ON: Boolean("on", 0, Parameter, Fixed).start(true) => on;
        NAME: String("name", 0, Parameter, Fixed).start("x") => name;
        MODE: Enumeration<Mode>("mode", 0, Parameter, Fixed).start(Mode::Fast) => mode;
        OTHER: Enumeration<Mode>("other", 1, Parameter, Fixed)
            => get(|m| m.other), set(|m, v| {
                m.other = v;
                Ok(())
            });
        TWICE: Integer("twice", 2, Output, Discrete) => get(|m| 2 * m.n);
    }

    #[test]
    fn every_base_type_declares_its_entry_and_accessors() {
        let t = Every::VARIABLES;
        assert_eq!((vr::ON, vr::OTHER, vr::TWICE), (0, 1, 2));
        assert_eq!(t[0].kind, VarKind::Boolean { start: Some(true) });
        assert_eq!(t[1].kind, VarKind::String { start: Some("x") });
        assert!(matches!(
            t[2].kind,
            VarKind::Enumeration { declared_type, start: Some(2) } if declared_type.name == "Mode"
        ));
        let mut m = Every {
            n: 21,
            ..Every::default()
        };
        let Access::Boolean {
            set: Some(set),
            get,
        } = Every::ACCESS[0]
        else {
            panic!()
        };
        set(&mut m, true).unwrap();
        assert!(get(&m));
        let Access::String {
            set: Some(set),
            get,
        } = Every::ACCESS[1]
        else {
            panic!()
        };
        set(&mut m, "file.json").unwrap();
        assert_eq!(get(&m), "file.json");
        for i in [2, 3] {
            let Access::Integer {
                set: Some(set),
                get,
            } = Every::ACCESS[i]
            else {
                panic!()
            };
            set(&mut m, 2).unwrap();
            assert_eq!(get(&m), 2);
            assert!(set(&mut m, 3).unwrap_err().contains("3 is no item of Mode"));
        }
        assert_eq!((m.mode, m.other), (Mode::Fast, Mode::Fast));
        let Access::Integer { set: None, get } = Every::ACCESS[4] else {
            panic!()
        };
        assert_eq!(get(&m), 42);
        assert_eq!(
            "medium".parse::<Mode>().unwrap_err().to_string(),
            "unknown mode `medium`; expected one of slow, fast"
        );
        assert_eq!(
            Mode::TYPE.items,
            &[("slow", "Carefully"), ("fast", "Quickly")]
        );
    }
}
