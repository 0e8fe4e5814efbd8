//! Enumeration types as Rust enums: the static description of a `<SimpleType>` with
//! `<Enumeration>` items ([`EnumType`]), the trait of a Rust enum that is one
//! ([`Enumeration`]) and the macro that writes both from one list of items
//! ([`enumeration!`](crate::enumeration!)). Here, below the export layer, so that a crate
//! whose own types are FMU parameters (the feedforward kind of the model file) declares them
//! without depending on the FMI export layer.

/// An Enumeration type (a `<SimpleType>` of `<TypeDefinitions>`, a drop-down list in GUI
/// tools). Item `i` (0-based) has the value `i + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// `(name, description)` of each item.
    pub items: &'static [(&'static str, &'static str)],
}

impl EnumType {
    /// The value of the item called `name`; panics (at compile time in a `const`) when
    /// there is none.
    pub const fn value(&self, name: &str) -> i32 {
        let mut i = 0;
        while i < self.items.len() {
            if str_eq(self.items[i].0, name) {
                return i as i32 + 1;
            }
            i += 1;
        }
        panic!("no such item of the Enumeration type")
    }

    /// The value of the item called `name`, if any.
    pub fn value_of(&self, name: &str) -> Option<i32> {
        let i = self.items.iter().position(|(n, _)| *n == name)?;
        i32::try_from(i + 1).ok()
    }

    /// The name of the item with that value, if any.
    pub fn name_of(&self, value: i32) -> Option<&'static str> {
        let i = usize::try_from(value).ok()?.checked_sub(1)?;
        self.items.get(i).map(|(n, _)| *n)
    }

    /// `1 = a, 2 = b, ...`: the items with their values, for messages.
    pub fn listing(&self) -> String {
        (1..)
            .zip(self.items)
            .map(|(value, (name, _))| format!("{value} = {name}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// A Rust enum that is an FMI Enumeration type: its items in value order (the first has
/// the value 1), with names and descriptions, written by
/// [`enumeration!`](crate::enumeration!) (which also gives the `const fn value` that a
/// declaration's `.start(item)` needs in a constant).
pub trait Enumeration: Copy + 'static {
    /// The `<SimpleType>`: type name, description, items.
    const TYPE: &'static EnumType;
    /// The item's value (1 for the first item).
    fn value(self) -> i32;
    /// The item of that value.
    fn from_value(value: i32) -> Option<Self>;
}

/// The item of `E` with that value, or why there is none (the layer checks values
/// against the table before a setter sees them, so this is a second line).
pub fn enum_item<E: Enumeration>(value: i32) -> Result<E, String> {
    E::from_value(value).ok_or_else(|| {
        format!(
            "{value} is no item of {}: {}",
            E::TYPE.name,
            E::TYPE.listing()
        )
    })
}

/// A name that is no item of an [`Enumeration`] (the `FromStr` error of an enum made by
/// [`enumeration!`](crate::enumeration!)): says which names there are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownItem {
    /// What `what` is called in the message (e.g. "feedforward kind").
    pub what: &'static str,
    /// The name given.
    pub given: String,
    /// The items' names.
    pub items: Vec<&'static str>,
}

impl std::fmt::Display for UnknownItem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "unknown {} `{}`; expected one of {}",
            self.what,
            self.given,
            self.items.join(", ")
        )
    }
}

impl std::error::Error for UnknownItem {}

/// Defines a fieldless enum that is an FMI Enumeration type ([`Enumeration`]): item `i`
/// (0-based) has the value `i + 1`, its name and description are the literals given.
/// Also defines `ALL`, `const fn value`, `name`, `description`, `Display` (the name) and
/// `FromStr` (by name, erring with [`UnknownItem`]); derives `Debug, Clone, Copy,
/// PartialEq, Eq, Hash` (add others, e.g. serde's, as attributes).
///
/// ```
/// model_description::enumeration! {
///     /// How the lamp is lit.
///     pub enum Mode: "Mode" = "Lighting mode", what "mode" {
///         Off = "off": "Dark",
///         On = "on": "Lit",
///     }
/// }
/// use model_description::enumeration::Enumeration;
/// assert_eq!(Mode::On.value(), 2);
/// assert_eq!("off".parse::<Mode>(), Ok(Mode::Off));
/// assert_eq!(Mode::TYPE.items[1], ("on", "Lit"));
/// ```
#[macro_export]
macro_rules! enumeration {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $type_name:literal = $type_description:literal, what $what:literal {
            $( $(#[$item_meta:meta])* $item:ident = $item_name:literal : $item_description:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$item_meta])* $item ),+
        }

        // Generated API: an enum that uses only some of it must not warn.
        #[allow(dead_code)]
        impl $name {
            /// Every item, in value order.
            pub const ALL: &'static [$name] = &[$($name::$item),+];

            /// The item's value in the FMU: 1 for the first item.
            pub const fn value(self) -> i32 {
                self as i32 + 1
            }

            /// The item's name, as in the FMU and in files.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$item => $item_name),+
                }
            }

            /// The item's description.
            pub const fn description(self) -> &'static str {
                match self {
                    $($name::$item => $item_description),+
                }
            }
        }

        impl $crate::enumeration::Enumeration for $name {
            const TYPE: &'static $crate::enumeration::EnumType = &$crate::enumeration::EnumType {
                name: $type_name,
                description: $type_description,
                items: &[$(($item_name, $item_description)),+],
            };

            fn value(self) -> i32 {
                $name::value(self)
            }

            fn from_value(value: i32) -> Option<Self> {
                let i = usize::try_from(value).ok()?.checked_sub(1)?;
                Self::ALL.get(i).copied()
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $name {
            type Err = $crate::enumeration::UnknownItem;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|item| item.name() == s)
                    .ok_or_else(|| $crate::enumeration::UnknownItem {
                        what: $what,
                        given: s.to_owned(),
                        items: Self::ALL.iter().map(|item| item.name()).collect(),
                    })
            }
        }
    };
}
