//! [`Fmi3Functions`]: the co-simulation function table of a loaded FMU binary (feature
//! `loader`).
//!
//! The functions a plain co-simulation run calls (instantiate, initialize, get and set
//! every type, step, terminate, reset, free, debug logging, version) are required: a
//! binary without one of them is an error naming it. The others serve capabilities an
//! importer may not use (FMU states, derivatives, dependencies, clocks, event mode,
//! configuration mode) or other interfaces (model exchange, scheduled execution); they are
//! `Option`s, so an FMU that leaves one out still loads, and [`Fmi3Functions::absent`] says
//! which are missing. [`exported_interfaces`] tells which interfaces a binary can be
//! instantiated as, so an importer refuses a model-exchange-only binary by name.

use std::ffi::{CStr, c_void};

use libloading::Library;

use crate::functions::*;

/// A function the binary does not export.
#[derive(Debug, thiserror::Error)]
#[error("the library does not export {}: {source}", .name.to_string_lossy())]
pub struct MissingFunction {
    pub name: &'static CStr,
    #[source]
    pub source: libloading::Error,
}

/// Resolves `name` as a function pointer of type `T`.
///
/// # Safety
/// `T` is the C signature of `name` (the table's row guarantees it).
unsafe fn symbol<T: Copy>(lib: &Library, name: &'static CStr) -> Result<T, MissingFunction> {
    // SAFETY: per the contract; the pointer is copied out of the `Symbol`, and the caller of
    // `load` keeps the library loaded while it uses it.
    unsafe { lib.get::<T>(name.to_bytes_with_nul()) }
        .map(|s| *s)
        .map_err(|source| MissingFunction { name, source })
}

macro_rules! field_type {
    (required $Type:ident) => { $Type };
    (optional $Type:ident) => { Option<$Type> };
}

/// `load`: a required function must resolve, an optional one may be absent.
macro_rules! resolve {
    (required $lib:ident $symbol:ident) => {
        symbol($lib, symbols::$symbol)?
    };
    (optional $lib:ident $symbol:ident) => {
        symbol($lib, symbols::$symbol).ok()
    };
}

/// `load_every`: every function must resolve.
macro_rules! resolve_every {
    (required $lib:ident $symbol:ident) => {
        symbol($lib, symbols::$symbol)?
    };
    (optional $lib:ident $symbol:ident) => {
        Some(symbol($lib, symbols::$symbol)?)
    };
}

macro_rules! is_absent {
    (required $value:expr) => {
        false
    };
    (optional $value:expr) => {
        $value.is_none()
    };
}

macro_rules! declare_loader {
    ($(
        $(#[doc = $doc:literal])*
        $need:ident $iface:ident $field:ident : $Type:ident = $symbol:ident (
            $($arg:ident : $arg_ty:ty),* $(,)?
        ) $(-> $ret:ty)?;
    )*) => {
        /// Every FMI 3.0 function of one binary: those of a co-simulation run as function
        /// pointers, the others as `Option`s. The pointers are valid while the library
        /// they came from stays loaded; keep both together.
        #[derive(Debug, Clone, Copy)]
        pub struct Fmi3Functions {
            $(
                #[doc = concat!(
                    "`", stringify!($symbol), "` (", stringify!($need), ", ",
                    stringify!($iface), ")."
                )]
                pub $field: field_type!($need $Type),
            )*
        }

        impl Fmi3Functions {
            /// Resolves the table; a missing required function is an error naming it.
            ///
            /// # Safety
            /// `lib` is an FMI 3.0 binary whose `fmi3*` symbols have the standard's
            /// signatures, and the returned pointers are called only while `lib` is loaded.
            pub unsafe fn load(lib: &Library) -> Result<Fmi3Functions, MissingFunction> {
                // SAFETY: each row's type is the C signature of its symbol.
                unsafe { Ok(Fmi3Functions { $($field: resolve!($need lib $symbol),)* }) }
            }

            /// Like [`Fmi3Functions::load`], but an absent optional function is an error
            /// too: every `Option` of the result is `Some`.
            ///
            /// # Safety
            /// As for [`Fmi3Functions::load`].
            pub unsafe fn load_every(lib: &Library) -> Result<Fmi3Functions, MissingFunction> {
                // SAFETY: each row's type is the C signature of its symbol.
                unsafe { Ok(Fmi3Functions { $($field: resolve_every!($need lib $symbol),)* }) }
            }

            /// The optional functions the binary does not export.
            pub fn absent(&self) -> Vec<&'static CStr> {
                let mut absent = Vec::new();
                $(
                    if is_absent!($need self.$field) {
                        absent.push(symbols::$symbol);
                    }
                )*
                absent
            }
        }
    };
}

fmi3_function_table!(declare_loader);

/// Whether `lib` exports `name` (only the address is looked up; nothing is called).
pub fn exports(lib: &Library, name: &CStr) -> bool {
    // SAFETY: the symbol is read as an untyped address and never called.
    unsafe { lib.get::<*const c_void>(name.to_bytes_with_nul()) }.is_ok()
}

/// The interfaces `lib` can be instantiated as: those whose `fmi3Instantiate*` it exports,
/// in the order model exchange, co-simulation, scheduled execution.
pub fn exported_interfaces(lib: &Library) -> Vec<Interface> {
    [
        (
            symbols::fmi3InstantiateModelExchange,
            Interface::ModelExchange,
        ),
        (
            symbols::fmi3InstantiateCoSimulation,
            Interface::CoSimulation,
        ),
        (
            symbols::fmi3InstantiateScheduledExecution,
            Interface::ScheduledExecution,
        ),
    ]
    .into_iter()
    .filter(|(name, _)| exports(lib, name))
    .map(|(_, interface)| interface)
    .collect()
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    /// The C library is loaded in every Linux process and exports no fmi3 function.
    fn libc() -> Library {
        // SAFETY: libc is already loaded; opening it again runs no initializer.
        unsafe { Library::new("libc.so.6") }.unwrap()
    }

    #[test]
    fn a_library_without_fmi_functions_fails_naming_the_first_required_one() {
        // SAFETY: the table is not used (the load fails).
        let err = unsafe { Fmi3Functions::load(&libc()) }.unwrap_err();
        assert_eq!(err.name, c"fmi3GetVersion");
        assert!(
            err.to_string()
                .starts_with("the library does not export fmi3GetVersion: "),
            "{err}"
        );
        assert!(exports(&libc(), c"calloc"));
        assert!(!exports(&libc(), symbols::fmi3DoStep));
        assert_eq!(exported_interfaces(&libc()), []);
    }
}
