//! The 34 functions of FMI 2.0 co-simulation (the common ones and the co-simulation ones),
//! each as a function-pointer type and a symbol name, from one table.
//!
//! The table is the macro `fmi2_function_table!`: each row gives the loader's field name,
//! whether an importer needs the function for a plain co-simulation run (`required`) or
//! only for a capability (`optional`), the type name, the C symbol and the signature of
//! `fmi2FunctionTypes.h`. It hands the rows to another macro, so the types and symbols here
//! and the loader's table ([`crate::loader`]) come from the same rows: a symbol can only be
//! resolved as the type its row declares.

use std::ffi::CStr;

use crate::callbacks::Fmi2CallbackFunctions;
use crate::status::Fmi2Status;
use crate::types::*;

/// Calls `$callback! { rows }` with every row of the FMI 2.0 co-simulation function table.
macro_rules! fmi2_function_table {
    ($callback:ident) => {
        $callback! {
            /// `fmi2GetTypesPlatform()`: [`FMI2_TYPES_PLATFORM`] for the default types.
            required get_types_platform: Fmi2GetTypesPlatform = fmi2GetTypesPlatform() -> Fmi2String;
            /// `fmi2GetVersion()`: [`FMI2_VERSION`].
            required get_version: Fmi2GetVersion = fmi2GetVersion() -> Fmi2String;
            /// `fmi2SetDebugLogging`: with `n_categories == 0`, `logging_on` applies to all.
            required set_debug_logging: Fmi2SetDebugLogging = fmi2SetDebugLogging(
                c: Fmi2Component,
                logging_on: Fmi2Boolean,
                n_categories: usize,
                categories: *const Fmi2String,
            ) -> Fmi2Status;
            /// `fmi2Instantiate`: NULL on failure (the logger says why).
            required instantiate: Fmi2Instantiate = fmi2Instantiate(
                instance_name: Fmi2String,
                fmu_type: Fmi2Type,
                fmu_guid: Fmi2String,
                fmu_resource_location: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component;
            /// `fmi2FreeInstance`.
            required free_instance: Fmi2FreeInstance = fmi2FreeInstance(c: Fmi2Component);
            /// `fmi2SetupExperiment`.
            required setup_experiment: Fmi2SetupExperiment = fmi2SetupExperiment(
                c: Fmi2Component,
                tolerance_defined: Fmi2Boolean,
                tolerance: Fmi2Real,
                start_time: Fmi2Real,
                stop_time_defined: Fmi2Boolean,
                stop_time: Fmi2Real,
            ) -> Fmi2Status;
            /// `fmi2EnterInitializationMode`.
            required enter_initialization_mode: Fmi2EnterInitializationMode =
                fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status;
            /// `fmi2ExitInitializationMode`.
            required exit_initialization_mode: Fmi2ExitInitializationMode =
                fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status;
            /// `fmi2Terminate`.
            required terminate: Fmi2Terminate = fmi2Terminate(c: Fmi2Component) -> Fmi2Status;
            /// `fmi2Reset`.
            required reset: Fmi2Reset = fmi2Reset(c: Fmi2Component) -> Fmi2Status;
            /// `fmi2GetReal`.
            required get_real: Fmi2GetReal = fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Real,
            ) -> Fmi2Status;
            /// `fmi2GetInteger`.
            required get_integer: Fmi2GetInteger = fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status;
            /// `fmi2GetBoolean`.
            required get_boolean: Fmi2GetBoolean = fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status;
            /// `fmi2GetString`: the strings stay valid until the instance's next call.
            required get_string: Fmi2GetString = fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2String,
            ) -> Fmi2Status;
            /// `fmi2SetReal`.
            required set_real: Fmi2SetReal = fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Real,
            ) -> Fmi2Status;
            /// `fmi2SetInteger`.
            required set_integer: Fmi2SetInteger = fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Integer,
            ) -> Fmi2Status;
            /// `fmi2SetBoolean`.
            required set_boolean: Fmi2SetBoolean = fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2Status;
            /// `fmi2SetString`.
            required set_string: Fmi2SetString = fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2String,
            ) -> Fmi2Status;
            /// `fmi2GetFMUstate`: into `*state`, a new state if it is NULL.
            optional get_fmu_state: Fmi2GetFmuState = fmi2GetFMUstate(
                c: Fmi2Component,
                state: *mut Fmi2FmuState,
            ) -> Fmi2Status;
            /// `fmi2SetFMUstate`.
            optional set_fmu_state: Fmi2SetFmuState = fmi2SetFMUstate(
                c: Fmi2Component,
                state: Fmi2FmuState,
            ) -> Fmi2Status;
            /// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL.
            optional free_fmu_state: Fmi2FreeFmuState = fmi2FreeFMUstate(
                c: Fmi2Component,
                state: *mut Fmi2FmuState,
            ) -> Fmi2Status;
            /// `fmi2SerializedFMUstateSize`.
            optional serialized_fmu_state_size: Fmi2SerializedFmuStateSize =
                fmi2SerializedFMUstateSize(
                    c: Fmi2Component,
                    state: Fmi2FmuState,
                    size: *mut usize,
                ) -> Fmi2Status;
            /// `fmi2SerializeFMUstate`.
            optional serialize_fmu_state: Fmi2SerializeFmuState = fmi2SerializeFMUstate(
                c: Fmi2Component,
                state: Fmi2FmuState,
                serialized_state: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status;
            /// `fmi2DeSerializeFMUstate`.
            optional deserialize_fmu_state: Fmi2DeSerializeFmuState = fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                serialized_state: *const Fmi2Byte,
                size: usize,
                state: *mut Fmi2FmuState,
            ) -> Fmi2Status;
            /// `fmi2GetDirectionalDerivative`.
            optional get_directional_derivative: Fmi2GetDirectionalDerivative =
                fmi2GetDirectionalDerivative(
                    c: Fmi2Component,
                    v_unknown_ref: *const Fmi2ValueReference,
                    n_unknown: usize,
                    v_known_ref: *const Fmi2ValueReference,
                    n_known: usize,
                    dv_known: *const Fmi2Real,
                    dv_unknown: *mut Fmi2Real,
                ) -> Fmi2Status;
            /// `fmi2SetRealInputDerivatives`.
            optional set_real_input_derivatives: Fmi2SetRealInputDerivatives =
                fmi2SetRealInputDerivatives(
                    c: Fmi2Component,
                    vr: *const Fmi2ValueReference,
                    nvr: usize,
                    order: *const Fmi2Integer,
                    value: *const Fmi2Real,
                ) -> Fmi2Status;
            /// `fmi2GetRealOutputDerivatives`.
            optional get_real_output_derivatives: Fmi2GetRealOutputDerivatives =
                fmi2GetRealOutputDerivatives(
                    c: Fmi2Component,
                    vr: *const Fmi2ValueReference,
                    nvr: usize,
                    order: *const Fmi2Integer,
                    value: *mut Fmi2Real,
                ) -> Fmi2Status;
            /// `fmi2DoStep`.
            required do_step: Fmi2DoStep = fmi2DoStep(
                c: Fmi2Component,
                current_communication_point: Fmi2Real,
                communication_step_size: Fmi2Real,
                no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
            ) -> Fmi2Status;
            /// `fmi2CancelStep`.
            optional cancel_step: Fmi2CancelStep = fmi2CancelStep(c: Fmi2Component) -> Fmi2Status;
            /// `fmi2GetStatus`.
            optional get_status: Fmi2GetStatus = fmi2GetStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Status,
            ) -> Fmi2Status;
            /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
            optional get_real_status: Fmi2GetRealStatus = fmi2GetRealStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Real,
            ) -> Fmi2Status;
            /// `fmi2GetIntegerStatus`.
            optional get_integer_status: Fmi2GetIntegerStatus = fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status;
            /// `fmi2GetBooleanStatus`: `fmi2Terminated`, whether the slave wants to end the
            /// simulation (after an `fmi2Discard` of `fmi2DoStep`).
            optional get_boolean_status: Fmi2GetBooleanStatus = fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status;
            /// `fmi2GetStringStatus`.
            optional get_string_status: Fmi2GetStringStatus = fmi2GetStringStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2String,
            ) -> Fmi2Status;
        }
    };
}
#[cfg_attr(not(feature = "loader"), allow(unused_imports))]
pub(crate) use fmi2_function_table;

/// The function-pointer types and the `symbols` module.
macro_rules! declare_types_and_symbols {
    ($(
        $(#[doc = $doc:literal])*
        $need:ident $field:ident : $Type:ident = $symbol:ident (
            $($arg:ident : $arg_ty:ty),* $(,)?
        ) $(-> $ret:ty)?;
    )*) => {
        $(
            $(#[doc = $doc])*
            pub type $Type = unsafe extern "C" fn($($arg: $arg_ty),*) $(-> $ret)?;
        )*

        /// The C symbol of each function, named as the function.
        #[allow(non_upper_case_globals)]
        pub mod symbols {
            use std::ffi::CStr;

            $(
                #[doc = concat!("`", stringify!($symbol), "`.")]
                pub const $symbol: &CStr = super::c_name(concat!(stringify!($symbol), "\0"));
            )*

            /// All of them, in the order of the standard's chapters.
            pub const ALL: &[&CStr] = &[$($symbol),*];
        }
    };
}

fmi2_function_table!(declare_types_and_symbols);

/// A NUL-terminated literal as a `&CStr`, at compile time.
const fn c_name(with_nul: &'static str) -> &'static CStr {
    match CStr::from_bytes_with_nul(with_nul.as_bytes()) {
        Ok(name) => name,
        Err(_) => panic!("a symbol name is one NUL-terminated identifier"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_are_34_distinct_fmi2_symbols() {
        assert_eq!(symbols::ALL.len(), 34);
        let mut names: Vec<&str> = symbols::ALL.iter().map(|s| s.to_str().unwrap()).collect();
        assert!(names.iter().all(|n| n.starts_with("fmi2")), "{names:?}");
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 34);
        assert_eq!(symbols::fmi2DoStep, c"fmi2DoStep");
        assert_eq!(symbols::fmi2GetFMUstate, c"fmi2GetFMUstate");
        assert_eq!(symbols::fmi2DeSerializeFMUstate, c"fmi2DeSerializeFMUstate");
    }
}
