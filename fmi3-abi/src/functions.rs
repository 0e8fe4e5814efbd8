//! Every function of `fmi3FunctionTypes.h` (75: the common ones, model exchange,
//! co-simulation and scheduled execution), each as a function-pointer type and a symbol
//! name, from one table.
//!
//! The table is the macro `fmi3_function_table!`: each row gives the loader's field name,
//! whether an importer needs the function for a plain co-simulation run (`required`) or
//! only for a capability (`optional`), the interface it belongs to ([`Interface`]), the type
//! name, the C symbol and the signature of the header. It hands the rows to another macro,
//! so the types and symbols here and the loader's table (module `loader`) come from the
//! same rows: a symbol can only be resolved as the type its row declares. The model
//! exchange and scheduled execution rows are there so an importer that supports neither
//! can still name what an FMU offers and refuse it by name.

use std::ffi::CStr;

use crate::callbacks::*;
use crate::status::Fmi3Status;
use crate::types::*;

/// The interface of the standard a function belongs to (FMI 3.0 sections 3, 4 and 5 and
/// the common functions of section 2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interface {
    /// Common to every interface (section 2.3).
    Common,
    /// Model exchange only (section 3).
    ModelExchange,
    /// Co-simulation only (section 4).
    CoSimulation,
    /// Scheduled execution only (section 5).
    ScheduledExecution,
}

/// One row of the table, as data: what an importer reports about a function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FunctionInfo {
    pub symbol: &'static CStr,
    pub interface: Interface,
    /// Needed by a plain co-simulation run (the loader's non-`Option` fields).
    pub required: bool,
}

/// Calls `$callback! { rows }` with every row of the FMI 3.0 function table.
macro_rules! fmi3_function_table {
    ($callback:ident) => {
        $callback! {
            /// `fmi3GetVersion()`: [`FMI3_VERSION`].
            required common get_version: Fmi3GetVersion = fmi3GetVersion() -> Fmi3String;
            /// `fmi3SetDebugLogging`: with `n_categories == 0`, `logging_on` applies to all.
            required common set_debug_logging: Fmi3SetDebugLogging = fmi3SetDebugLogging(
                instance: Fmi3Instance,
                logging_on: Fmi3Boolean,
                n_categories: usize,
                categories: *const Fmi3String,
            ) -> Fmi3Status;
            /// `fmi3InstantiateModelExchange`: NULL on failure.
            optional model_exchange instantiate_model_exchange: Fmi3InstantiateModelExchange =
                fmi3InstantiateModelExchange(
                    instance_name: Fmi3String,
                    instantiation_token: Fmi3String,
                    resource_path: Fmi3String,
                    visible: Fmi3Boolean,
                    logging_on: Fmi3Boolean,
                    instance_environment: Fmi3InstanceEnvironment,
                    log_message: Option<Fmi3LogMessageCallback>,
                ) -> Fmi3Instance;
            /// `fmi3InstantiateCoSimulation`: NULL on failure (the log callback says why).
            /// `resource_path` is a native path ending in a separator, not FMI 2.0's URI.
            required co_simulation instantiate_co_simulation: Fmi3InstantiateCoSimulation =
                fmi3InstantiateCoSimulation(
                    instance_name: Fmi3String,
                    instantiation_token: Fmi3String,
                    resource_path: Fmi3String,
                    visible: Fmi3Boolean,
                    logging_on: Fmi3Boolean,
                    event_mode_used: Fmi3Boolean,
                    early_return_allowed: Fmi3Boolean,
                    required_intermediate_variables: *const Fmi3ValueReference,
                    n_required_intermediate_variables: usize,
                    instance_environment: Fmi3InstanceEnvironment,
                    log_message: Option<Fmi3LogMessageCallback>,
                    intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
                ) -> Fmi3Instance;
            /// `fmi3InstantiateScheduledExecution`: NULL on failure.
            optional scheduled_execution instantiate_scheduled_execution:
                Fmi3InstantiateScheduledExecution = fmi3InstantiateScheduledExecution(
                    instance_name: Fmi3String,
                    instantiation_token: Fmi3String,
                    resource_path: Fmi3String,
                    visible: Fmi3Boolean,
                    logging_on: Fmi3Boolean,
                    instance_environment: Fmi3InstanceEnvironment,
                    log_message: Option<Fmi3LogMessageCallback>,
                    clock_update: Option<Fmi3ClockUpdateCallback>,
                    lock_preemption: Option<Fmi3LockPreemptionCallback>,
                    unlock_preemption: Option<Fmi3UnlockPreemptionCallback>,
                ) -> Fmi3Instance;
            /// `fmi3FreeInstance`.
            required common free_instance: Fmi3FreeInstance = fmi3FreeInstance(
                instance: Fmi3Instance,
            );
            /// `fmi3EnterInitializationMode`: FMI 2.0's `fmi2SetupExperiment` folded in.
            required common enter_initialization_mode: Fmi3EnterInitializationMode =
                fmi3EnterInitializationMode(
                    instance: Fmi3Instance,
                    tolerance_defined: Fmi3Boolean,
                    tolerance: Fmi3Float64,
                    start_time: Fmi3Float64,
                    stop_time_defined: Fmi3Boolean,
                    stop_time: Fmi3Float64,
                ) -> Fmi3Status;
            /// `fmi3ExitInitializationMode`.
            required common exit_initialization_mode: Fmi3ExitInitializationMode =
                fmi3ExitInitializationMode(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3EnterEventMode`: only with `hasEventMode` and event mode used.
            optional common enter_event_mode: Fmi3EnterEventMode =
                fmi3EnterEventMode(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3Terminate`.
            required common terminate: Fmi3Terminate =
                fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3Reset`.
            required common reset: Fmi3Reset = fmi3Reset(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3GetFloat32`: `n_values` counts array elements, not value references.
            required common get_float32: Fmi3GetFloat32 = fmi3GetFloat32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Float32,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetFloat64`: `n_values` counts array elements, not value references.
            required common get_float64: Fmi3GetFloat64 = fmi3GetFloat64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Float64,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetInt8`: `n_values` counts array elements, not value references.
            required common get_int8: Fmi3GetInt8 = fmi3GetInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int8,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetUInt8`: `n_values` counts array elements, not value references.
            required common get_uint8: Fmi3GetUInt8 = fmi3GetUInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt8,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetInt16`: `n_values` counts array elements, not value references.
            required common get_int16: Fmi3GetInt16 = fmi3GetInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int16,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetUInt16`: `n_values` counts array elements, not value references.
            required common get_uint16: Fmi3GetUInt16 = fmi3GetUInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt16,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetInt32`: `n_values` counts array elements, not value references.
            required common get_int32: Fmi3GetInt32 = fmi3GetInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int32,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetUInt32`: `n_values` counts array elements, not value references.
            required common get_uint32: Fmi3GetUInt32 = fmi3GetUInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt32,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetInt64`: `n_values` counts array elements, not value references.
            required common get_int64: Fmi3GetInt64 = fmi3GetInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int64,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetUInt64`: `n_values` counts array elements, not value references.
            required common get_uint64: Fmi3GetUInt64 = fmi3GetUInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt64,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetBoolean`: `n_values` counts array elements, not value references.
            required common get_boolean: Fmi3GetBoolean = fmi3GetBoolean(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetString`: `n_values` counts array elements, not value references.
            required common get_string: Fmi3GetString = fmi3GetString(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3String,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetBinary`: each value's length in `value_sizes`.
            required common get_binary: Fmi3GetBinary = fmi3GetBinary(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                value_sizes: *mut usize,
                values: *mut Fmi3Binary,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3GetClock`.
            optional common get_clock: Fmi3GetClock = fmi3GetClock(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Clock,
            ) -> Fmi3Status;
            /// `fmi3SetFloat32`: `n_values` counts array elements, not value references.
            required common set_float32: Fmi3SetFloat32 = fmi3SetFloat32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Float32,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetFloat64`: `n_values` counts array elements, not value references.
            required common set_float64: Fmi3SetFloat64 = fmi3SetFloat64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Float64,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetInt8`: `n_values` counts array elements, not value references.
            required common set_int8: Fmi3SetInt8 = fmi3SetInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int8,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetUInt8`: `n_values` counts array elements, not value references.
            required common set_uint8: Fmi3SetUInt8 = fmi3SetUInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt8,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetInt16`: `n_values` counts array elements, not value references.
            required common set_int16: Fmi3SetInt16 = fmi3SetInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int16,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetUInt16`: `n_values` counts array elements, not value references.
            required common set_uint16: Fmi3SetUInt16 = fmi3SetUInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt16,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetInt32`: `n_values` counts array elements, not value references.
            required common set_int32: Fmi3SetInt32 = fmi3SetInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int32,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetUInt32`: `n_values` counts array elements, not value references.
            required common set_uint32: Fmi3SetUInt32 = fmi3SetUInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt32,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetInt64`: `n_values` counts array elements, not value references.
            required common set_int64: Fmi3SetInt64 = fmi3SetInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int64,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetUInt64`: `n_values` counts array elements, not value references.
            required common set_uint64: Fmi3SetUInt64 = fmi3SetUInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt64,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetBoolean`: `n_values` counts array elements, not value references.
            required common set_boolean: Fmi3SetBoolean = fmi3SetBoolean(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetString`: `n_values` counts array elements, not value references.
            required common set_string: Fmi3SetString = fmi3SetString(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3String,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetBinary`.
            required common set_binary: Fmi3SetBinary = fmi3SetBinary(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                value_sizes: *const usize,
                values: *const Fmi3Binary,
                n_values: usize,
            ) -> Fmi3Status;
            /// `fmi3SetClock`.
            optional common set_clock: Fmi3SetClock = fmi3SetClock(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Clock,
            ) -> Fmi3Status;
            /// `fmi3GetNumberOfVariableDependencies`.
            optional common get_number_of_variable_dependencies:
                Fmi3GetNumberOfVariableDependencies = fmi3GetNumberOfVariableDependencies(
                    instance: Fmi3Instance,
                    value_reference: Fmi3ValueReference,
                    n_dependencies: *mut usize,
                ) -> Fmi3Status;
            /// `fmi3GetVariableDependencies`.
            optional common get_variable_dependencies: Fmi3GetVariableDependencies =
                fmi3GetVariableDependencies(
                    instance: Fmi3Instance,
                    dependent: Fmi3ValueReference,
                    element_indices_of_dependent: *mut usize,
                    independents: *mut Fmi3ValueReference,
                    element_indices_of_independents: *mut usize,
                    dependency_kinds: *mut Fmi3DependencyKind,
                    n_dependencies: usize,
                ) -> Fmi3Status;
            /// `fmi3GetFMUState`: into `*state`, a new state if it is NULL.
            optional common get_fmu_state: Fmi3GetFmuState = fmi3GetFMUState(
                instance: Fmi3Instance,
                state: *mut Fmi3FmuState,
            ) -> Fmi3Status;
            /// `fmi3SetFMUState`.
            optional common set_fmu_state: Fmi3SetFmuState = fmi3SetFMUState(
                instance: Fmi3Instance,
                state: Fmi3FmuState,
            ) -> Fmi3Status;
            /// `fmi3FreeFMUState`: frees `*state` and sets it to NULL.
            optional common free_fmu_state: Fmi3FreeFmuState = fmi3FreeFMUState(
                instance: Fmi3Instance,
                state: *mut Fmi3FmuState,
            ) -> Fmi3Status;
            /// `fmi3SerializedFMUStateSize`.
            optional common serialized_fmu_state_size: Fmi3SerializedFmuStateSize =
                fmi3SerializedFMUStateSize(
                    instance: Fmi3Instance,
                    state: Fmi3FmuState,
                    size: *mut usize,
                ) -> Fmi3Status;
            /// `fmi3SerializeFMUState`.
            optional common serialize_fmu_state: Fmi3SerializeFmuState = fmi3SerializeFMUState(
                instance: Fmi3Instance,
                state: Fmi3FmuState,
                serialized_state: *mut Fmi3Byte,
                size: usize,
            ) -> Fmi3Status;
            /// `fmi3DeserializeFMUState` (FMI 2.0 spelled it `DeSerialize`).
            optional common deserialize_fmu_state: Fmi3DeserializeFmuState =
                fmi3DeserializeFMUState(
                    instance: Fmi3Instance,
                    serialized_state: *const Fmi3Byte,
                    size: usize,
                    state: *mut Fmi3FmuState,
                ) -> Fmi3Status;
            /// `fmi3GetDirectionalDerivative`.
            optional common get_directional_derivative: Fmi3GetDirectionalDerivative =
                fmi3GetDirectionalDerivative(
                    instance: Fmi3Instance,
                    unknowns: *const Fmi3ValueReference,
                    n_unknowns: usize,
                    knowns: *const Fmi3ValueReference,
                    n_knowns: usize,
                    seed: *const Fmi3Float64,
                    n_seed: usize,
                    sensitivity: *mut Fmi3Float64,
                    n_sensitivity: usize,
                ) -> Fmi3Status;
            /// `fmi3GetAdjointDerivative`.
            optional common get_adjoint_derivative: Fmi3GetAdjointDerivative =
                fmi3GetAdjointDerivative(
                    instance: Fmi3Instance,
                    unknowns: *const Fmi3ValueReference,
                    n_unknowns: usize,
                    knowns: *const Fmi3ValueReference,
                    n_knowns: usize,
                    seed: *const Fmi3Float64,
                    n_seed: usize,
                    sensitivity: *mut Fmi3Float64,
                    n_sensitivity: usize,
                ) -> Fmi3Status;
            /// `fmi3EnterConfigurationMode`: only for FMUs with structural parameters.
            optional common enter_configuration_mode: Fmi3EnterConfigurationMode =
                fmi3EnterConfigurationMode(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3ExitConfigurationMode`.
            optional common exit_configuration_mode: Fmi3ExitConfigurationMode =
                fmi3ExitConfigurationMode(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3GetIntervalDecimal`.
            optional common get_interval_decimal: Fmi3GetIntervalDecimal =
                fmi3GetIntervalDecimal(
                    instance: Fmi3Instance,
                    value_references: *const Fmi3ValueReference,
                    n_value_references: usize,
                    intervals: *mut Fmi3Float64,
                    qualifiers: *mut Fmi3IntervalQualifier,
                ) -> Fmi3Status;
            /// `fmi3GetIntervalFraction`.
            optional common get_interval_fraction: Fmi3GetIntervalFraction =
                fmi3GetIntervalFraction(
                    instance: Fmi3Instance,
                    value_references: *const Fmi3ValueReference,
                    n_value_references: usize,
                    counters: *mut Fmi3UInt64,
                    resolutions: *mut Fmi3UInt64,
                    qualifiers: *mut Fmi3IntervalQualifier,
                ) -> Fmi3Status;
            /// `fmi3GetShiftDecimal`.
            optional common get_shift_decimal: Fmi3GetShiftDecimal = fmi3GetShiftDecimal(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                shifts: *mut Fmi3Float64,
            ) -> Fmi3Status;
            /// `fmi3GetShiftFraction`.
            optional common get_shift_fraction: Fmi3GetShiftFraction = fmi3GetShiftFraction(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                counters: *mut Fmi3UInt64,
                resolutions: *mut Fmi3UInt64,
            ) -> Fmi3Status;
            /// `fmi3SetIntervalDecimal`.
            optional common set_interval_decimal: Fmi3SetIntervalDecimal =
                fmi3SetIntervalDecimal(
                    instance: Fmi3Instance,
                    value_references: *const Fmi3ValueReference,
                    n_value_references: usize,
                    intervals: *const Fmi3Float64,
                ) -> Fmi3Status;
            /// `fmi3SetIntervalFraction`.
            optional common set_interval_fraction: Fmi3SetIntervalFraction =
                fmi3SetIntervalFraction(
                    instance: Fmi3Instance,
                    value_references: *const Fmi3ValueReference,
                    n_value_references: usize,
                    counters: *const Fmi3UInt64,
                    resolutions: *const Fmi3UInt64,
                ) -> Fmi3Status;
            /// `fmi3SetShiftDecimal`.
            optional common set_shift_decimal: Fmi3SetShiftDecimal = fmi3SetShiftDecimal(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                shifts: *const Fmi3Float64,
            ) -> Fmi3Status;
            /// `fmi3SetShiftFraction`.
            optional common set_shift_fraction: Fmi3SetShiftFraction = fmi3SetShiftFraction(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                counters: *const Fmi3UInt64,
                resolutions: *const Fmi3UInt64,
            ) -> Fmi3Status;
            /// `fmi3EvaluateDiscreteStates`.
            optional common evaluate_discrete_states: Fmi3EvaluateDiscreteStates =
                fmi3EvaluateDiscreteStates(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3UpdateDiscreteStates`.
            optional common update_discrete_states: Fmi3UpdateDiscreteStates =
                fmi3UpdateDiscreteStates(
                    instance: Fmi3Instance,
                    discrete_states_need_update: *mut Fmi3Boolean,
                    terminate_simulation: *mut Fmi3Boolean,
                    nominals_of_continuous_states_changed: *mut Fmi3Boolean,
                    values_of_continuous_states_changed: *mut Fmi3Boolean,
                    next_event_time_defined: *mut Fmi3Boolean,
                    next_event_time: *mut Fmi3Float64,
                ) -> Fmi3Status;
            /// `fmi3EnterContinuousTimeMode`.
            optional model_exchange enter_continuous_time_mode: Fmi3EnterContinuousTimeMode =
                fmi3EnterContinuousTimeMode(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3CompletedIntegratorStep`.
            optional model_exchange completed_integrator_step: Fmi3CompletedIntegratorStep =
                fmi3CompletedIntegratorStep(
                    instance: Fmi3Instance,
                    no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
                    enter_event_mode: *mut Fmi3Boolean,
                    terminate_simulation: *mut Fmi3Boolean,
                ) -> Fmi3Status;
            /// `fmi3SetTime`.
            optional model_exchange set_time: Fmi3SetTime = fmi3SetTime(
                instance: Fmi3Instance,
                time: Fmi3Float64,
            ) -> Fmi3Status;
            /// `fmi3SetContinuousStates`.
            optional model_exchange set_continuous_states: Fmi3SetContinuousStates =
                fmi3SetContinuousStates(
                    instance: Fmi3Instance,
                    continuous_states: *const Fmi3Float64,
                    n_continuous_states: usize,
                ) -> Fmi3Status;
            /// `fmi3GetContinuousStateDerivatives`.
            optional model_exchange get_continuous_state_derivatives:
                Fmi3GetContinuousStateDerivatives = fmi3GetContinuousStateDerivatives(
                    instance: Fmi3Instance,
                    derivatives: *mut Fmi3Float64,
                    n_continuous_states: usize,
                ) -> Fmi3Status;
            /// `fmi3GetEventIndicators`.
            optional model_exchange get_event_indicators: Fmi3GetEventIndicators =
                fmi3GetEventIndicators(
                    instance: Fmi3Instance,
                    event_indicators: *mut Fmi3Float64,
                    n_event_indicators: usize,
                ) -> Fmi3Status;
            /// `fmi3GetContinuousStates`.
            optional model_exchange get_continuous_states: Fmi3GetContinuousStates =
                fmi3GetContinuousStates(
                    instance: Fmi3Instance,
                    continuous_states: *mut Fmi3Float64,
                    n_continuous_states: usize,
                ) -> Fmi3Status;
            /// `fmi3GetNominalsOfContinuousStates`.
            optional model_exchange get_nominals_of_continuous_states:
                Fmi3GetNominalsOfContinuousStates = fmi3GetNominalsOfContinuousStates(
                    instance: Fmi3Instance,
                    nominals: *mut Fmi3Float64,
                    n_continuous_states: usize,
                ) -> Fmi3Status;
            /// `fmi3GetNumberOfEventIndicators`.
            optional model_exchange get_number_of_event_indicators:
                Fmi3GetNumberOfEventIndicators = fmi3GetNumberOfEventIndicators(
                    instance: Fmi3Instance,
                    n_event_indicators: *mut usize,
                ) -> Fmi3Status;
            /// `fmi3GetNumberOfContinuousStates`.
            optional model_exchange get_number_of_continuous_states:
                Fmi3GetNumberOfContinuousStates = fmi3GetNumberOfContinuousStates(
                    instance: Fmi3Instance,
                    n_continuous_states: *mut usize,
                ) -> Fmi3Status;
            /// `fmi3EnterStepMode`: only after event mode.
            optional co_simulation enter_step_mode: Fmi3EnterStepMode =
                fmi3EnterStepMode(instance: Fmi3Instance) -> Fmi3Status;
            /// `fmi3GetOutputDerivatives`.
            optional co_simulation get_output_derivatives: Fmi3GetOutputDerivatives =
                fmi3GetOutputDerivatives(
                    instance: Fmi3Instance,
                    value_references: *const Fmi3ValueReference,
                    n_value_references: usize,
                    orders: *const Fmi3Int32,
                    values: *mut Fmi3Float64,
                    n_values: usize,
                ) -> Fmi3Status;
            /// `fmi3DoStep`: the FMU may ask to end the run (`terminate_simulation`) or return
            /// early; `last_successful_time` is where it got to either way.
            required co_simulation do_step: Fmi3DoStep = fmi3DoStep(
                instance: Fmi3Instance,
                current_communication_point: Fmi3Float64,
                communication_step_size: Fmi3Float64,
                no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut Fmi3Float64,
            ) -> Fmi3Status;
            /// `fmi3ActivateModelPartition`.
            optional scheduled_execution activate_model_partition: Fmi3ActivateModelPartition =
                fmi3ActivateModelPartition(
                    instance: Fmi3Instance,
                    clock_reference: Fmi3ValueReference,
                    activation_time: Fmi3Float64,
                ) -> Fmi3Status;
        }
    };
}
#[cfg_attr(not(feature = "loader"), allow(unused_imports))]
pub(crate) use fmi3_function_table;

macro_rules! interface {
    (common) => {
        Interface::Common
    };
    (model_exchange) => {
        Interface::ModelExchange
    };
    (co_simulation) => {
        Interface::CoSimulation
    };
    (scheduled_execution) => {
        Interface::ScheduledExecution
    };
}

macro_rules! is_required {
    (required) => {
        true
    };
    (optional) => {
        false
    };
}

/// The function-pointer types, the `symbols` module and [`FUNCTIONS`].
macro_rules! declare_types_and_symbols {
    ($(
        $(#[doc = $doc:literal])*
        $need:ident $iface:ident $field:ident : $Type:ident = $symbol:ident (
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

            /// All of them, in the order of `fmi3FunctionTypes.h`.
            pub const ALL: &[&CStr] = &[$($symbol),*];
        }

        /// Each function's signature as the Rust declaration spells it (argument types,
        /// then the return type, empty for none), which `tests/headers.rs` translates to C
        /// and checks against the header's typedef.
        #[doc(hidden)]
        pub const SIGNATURES: &[(&CStr, &[&str], &str)] = &[$(
            (symbols::$symbol, &[$(stringify!($arg_ty)),*], concat!("" $(, stringify!($ret))?)),
        )*];

        /// Every function with its interface and whether a co-simulation run needs it, in
        /// the order of `fmi3FunctionTypes.h`.
        pub const FUNCTIONS: &[FunctionInfo] = &[$(
            FunctionInfo {
                symbol: symbols::$symbol,
                interface: interface!($iface),
                required: is_required!($need),
            },
        )*];
    };
}

fmi3_function_table!(declare_types_and_symbols);

/// A NUL-terminated literal as a `&CStr`, at compile time.
const fn c_name(with_nul: &'static str) -> &'static CStr {
    match CStr::from_bytes_with_nul(with_nul.as_bytes()) {
        Ok(name) => name,
        Err(_) => panic!("a symbol name is one NUL-terminated identifier"),
    }
}

/// The row of `symbol`, if it is an FMI 3.0 function.
pub fn function_info(symbol: &CStr) -> Option<&'static FunctionInfo> {
    FUNCTIONS.iter().find(|f| f.symbol == symbol)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_are_75_distinct_fmi3_symbols() {
        assert_eq!(symbols::ALL.len(), 75);
        assert_eq!(FUNCTIONS.len(), 75);
        let mut names: Vec<&str> = symbols::ALL.iter().map(|s| s.to_str().unwrap()).collect();
        assert!(names.iter().all(|n| n.starts_with("fmi3")), "{names:?}");
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 75);
        assert_eq!(symbols::fmi3DoStep, c"fmi3DoStep");
        assert_eq!(symbols::fmi3GetFMUState, c"fmi3GetFMUState");
        assert_eq!(symbols::fmi3DeserializeFMUState, c"fmi3DeserializeFMUState");
    }

    #[test]
    fn each_function_knows_its_interface() {
        let info = |s| function_info(s).unwrap();
        assert_eq!(info(c"fmi3DoStep").interface, Interface::CoSimulation);
        assert!(info(c"fmi3DoStep").required);
        assert_eq!(info(c"fmi3SetTime").interface, Interface::ModelExchange);
        assert_eq!(
            info(c"fmi3ActivateModelPartition").interface,
            Interface::ScheduledExecution
        );
        assert_eq!(info(c"fmi3GetClock").interface, Interface::Common);
        assert!(!info(c"fmi3GetClock").required);
        assert_eq!(function_info(c"fmi2DoStep"), None);
        let per_interface = |i| FUNCTIONS.iter().filter(|f| f.interface == i).count();
        assert_eq!(per_interface(Interface::ModelExchange), 11);
        assert_eq!(per_interface(Interface::CoSimulation), 4);
        assert_eq!(per_interface(Interface::ScheduledExecution), 2);
    }
}
