//! FMU states, generic over `Model: Clone + Serialize + DeserializeOwned`: an `fmi2FMUstate`
//! is a boxed [`SavedState`]; its serialized form is JSON carrying the GUID, so bytes of
//! another FMU (or another build) are rejected.

use serde::{Deserialize, Serialize};

use crate::abi::*;
use crate::call_state::{CallState, mask};
use crate::guard::with_instance;
use crate::instance::Instance;
use crate::model::Model;

/// Everything `fmi2SetFMUstate` restores.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
struct SavedState<M> {
    guid: String,
    time: f64,
    state: CallState,
    terminate_requested: bool,
    model: M,
}

impl<M: Model> SavedState<M> {
    fn of(inst: &Instance<M>) -> Self {
        SavedState {
            guid: inst.guid.clone(),
            time: inst.time,
            state: inst.state,
            terminate_requested: inst.terminate_requested,
            model: inst.model.clone(),
        }
    }

    fn restore_into(&self, inst: &mut Instance<M>) {
        inst.time = self.time;
        inst.state = self.state;
        inst.terminate_requested = self.terminate_requested;
        inst.model = self.model.clone();
    }

    /// The checks of a restored state before anything of the instance changes: the
    /// layer's own (a finite time) and the model's ([`Model::check_restored`]).
    fn check(&self) -> Result<(), String> {
        if !self.time.is_finite() {
            return Err(format!("the state's time {} is not finite", self.time));
        }
        self.model
            .check_restored()
            .map_err(|why| format!("the state is refused, the instance is unchanged: {why}"))
    }

    fn to_bytes(&self) -> Result<Vec<u8>, String> {
        serde_json::to_vec(self).map_err(|e| format!("cannot serialize the FMU state: {e}"))
    }
}

/// Stores `saved` in `*slot`: a new allocation if `*slot` is NULL, else in place (the
/// standard lets the importer hand back a state to be overwritten).
///
/// # Safety
/// `slot` is valid; `*slot` is NULL or a state of this model not freed yet.
unsafe fn store<M: Model>(slot: *mut Fmi2FmuState, saved: SavedState<M>) {
    // SAFETY: per the contract.
    unsafe {
        if (*slot).is_null() {
            *slot = Box::into_raw(Box::new(saved)).cast();
        } else {
            *(*slot).cast::<SavedState<M>>() = saved;
        }
    }
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, F, mask::FMU_STATE, |inst| {
            if state.is_null() {
                return inst.reject(F, "FMUstate is NULL");
            }
            store(state, SavedState::of(inst));
            Fmi2Status::OK
        })
    }
}

/// `fmi2SetFMUstate`: also the way out of the Error state. The state is checked again
/// (`SavedState::check`) and refused, instance unchanged, if it does not hold together.
///
/// # Safety
/// See the module contract of [`crate::api`]; `state` is one this model returned.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, F, mask::FMU_STATE, |inst| {
            if state.is_null() {
                return inst.reject(F, "FMUstate is NULL");
            }
            let saved = &*state.cast::<SavedState<M>>();
            if let Err(why) = saved.check() {
                return inst.reject(F, &why);
            }
            saved.restore_into(inst);
            Fmi2Status::OK
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL; a NULL `*state` is a no-op.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, F, mask::FMU_STATE, |inst| {
            if state.is_null() {
                return inst.reject(F, "FMUstate is NULL");
            }
            if !(*state).is_null() {
                drop(Box::from_raw((*state).cast::<SavedState<M>>()));
                *state = std::ptr::null_mut();
            }
            Fmi2Status::OK
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, F, mask::FMU_STATE, |inst| {
            if state.is_null() || size.is_null() {
                return inst.reject(F, "FMUstate or size is NULL");
            }
            match (*state.cast::<SavedState<M>>()).to_bytes() {
                Ok(bytes) => {
                    *size = bytes.len();
                    Fmi2Status::OK
                }
                Err(why) => inst.reject(F, &why),
            }
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be the one `fmi2SerializedFMUstateSize` gave.
///
/// # Safety
/// See the module contract of [`crate::api`]; `bytes` has room for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, F, mask::FMU_STATE, |inst| {
            if state.is_null() || bytes.is_null() {
                return inst.reject(F, "FMUstate or serializedState is NULL");
            }
            let data = match (*state.cast::<SavedState<M>>()).to_bytes() {
                Ok(data) => data,
                Err(why) => return inst.reject(F, &why),
            };
            if data.len() != size {
                return inst.reject(
                    F,
                    &format!(
                        "size is {size}, the serialized state has {} bytes",
                        data.len()
                    ),
                );
            }
            std::ptr::copy_nonoverlapping(data.as_ptr(), bytes.cast::<u8>(), size);
            Fmi2Status::OK
        })
    }
}

/// `fmi2DeSerializeFMUstate`: rejects bytes that do not parse, carry another GUID or fail
/// `SavedState::check`.
///
/// # Safety
/// See the module contract of [`crate::api`]; `bytes` holds `size` bytes.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, F, mask::FMU_STATE, |inst| {
            if bytes.is_null() || state.is_null() {
                return inst.reject(F, "serializedState or FMUstate is NULL");
            }
            let data = std::slice::from_raw_parts(bytes.cast::<u8>(), size);
            let saved: SavedState<M> = match serde_json::from_slice(data) {
                Ok(saved) => saved,
                Err(e) => {
                    return inst.reject(F, &format!("not a serialized state of this FMU: {e}"));
                }
            };
            if saved.guid != inst.guid {
                return inst.reject(
                    F,
                    &format!("the state belongs to the FMU with GUID {}", saved.guid),
                );
            }
            if let Err(why) = saved.check() {
                return inst.reject(F, &why);
            }
            store(state, saved);
            Fmi2Status::OK
        })
    }
}
