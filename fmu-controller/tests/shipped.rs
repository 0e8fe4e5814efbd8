//! An exported controller through the C API: the GUID derived from the built-in one and
//! the resources folder is accepted only while the folder holds exactly what was
//! exported, and `resources/defaults.json` (the export layer's shipped start values) gives
//! the feedback start values (at instantiation and after a reset), a malformed one
//! failing instantiation with the reason, and values the controller refuses failing
//! initialization as set ones do.

mod common;

use std::path::Path;

use common::{fmi, guid as builtin, vr};
use fmi2_testkit::{Fmi2Status, file_uri};
use fmu_export::{START_VALUES_FILE, StartValues};
use pgnn_models::FeedforwardModel;
use pgnn_models::shipped::{derived_guid, resource_files};
use pgnn_physics::feedforward::MassFeedforward;
use pgnn_physics::params::TS;

const FB_GAIN: f64 = 2_105.547_206_6;
const FB_BANDWIDTH: f64 = 4.5;

fn shipped() -> StartValues {
    let mut values = StartValues::new();
    values.set("fb_gain", FB_GAIN).unwrap();
    values.set("fb_bandwidth", FB_BANDWIDTH).unwrap();
    values
}

/// A resources folder as an export writes it: a model and the defaults.
fn exported(dir: &Path) -> String {
    let model = FeedforwardModel::Mass(MassFeedforward { m: 8.1, ts: TS });
    std::fs::write(dir.join(pgnn_models::DEFAULT_FILE), model.to_json()).unwrap();
    std::fs::write(dir.join(START_VALUES_FILE), shipped().to_json()).unwrap();
    derived_guid(&builtin(), &resource_files(dir).unwrap())
}

#[test]
fn the_derived_guid_is_accepted_and_the_shipped_feedback_is_the_start() {
    let dir = tempfile::tempdir().unwrap();
    let guid = exported(dir.path());
    assert_ne!(guid, builtin());
    let uri = file_uri(dir.path());
    let inst = fmi()
        .try_instantiate_logging("exported", &guid, Some(&uri), true)
        .unwrap_or_else(|m| panic!("{m:?}"));
    let enter = || {
        assert_eq!(inst.setup(0.0), Fmi2Status::OK);
        assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    };
    enter();
    assert_eq!(inst.get_real(vr("fb_gain")), FB_GAIN);
    assert_eq!(inst.get_real(vr("fb_bandwidth")), FB_BANDWIDTH);
    // A set before initialization still wins, and a reset brings the shipped value back.
    assert_eq!(inst.set_real(&[(vr("fb_gain"), 3000.0)]), Fmi2Status::OK);
    assert_eq!(inst.get_real(vr("fb_gain")), 3000.0);
    assert_eq!(inst.reset(), Fmi2Status::OK);
    enter();
    assert_eq!(inst.get_real(vr("fb_gain")), FB_GAIN);
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    assert!(
        inst.messages()
            .iter()
            .any(|m| m.text.contains("feedback 2105.5472066 N/m at 4.5 Hz")),
        "{:?}",
        inst.messages()
    );
    // The built-in GUID is still accepted for the same folder.
    assert!(
        fmi()
            .try_instantiate("builtin", &builtin(), Some(&uri))
            .is_ok()
    );
}

#[test]
fn a_changed_or_added_resource_or_a_missing_folder_refuses_the_derived_guid() {
    let dir = tempfile::tempdir().unwrap();
    let guid = exported(dir.path());
    let uri = file_uri(dir.path());
    let refused = |what: &str| {
        let msgs = match fmi().try_instantiate(what, &guid, Some(&uri)) {
            Ok(_) => panic!("{what}: accepted"),
            Err(msgs) => msgs,
        };
        assert!(
            msgs.iter().any(|m| m.text.contains(&format!(
                "GUID {guid} does not match this FMU's GUID {}",
                builtin()
            ))),
            "{what}: {msgs:?}"
        );
    };
    std::fs::write(dir.path().join("notes.txt"), "added").unwrap();
    refused("a resource added");
    std::fs::remove_file(dir.path().join("notes.txt")).unwrap();
    assert!(fmi().try_instantiate("restored", &guid, Some(&uri)).is_ok());
    let model = FeedforwardModel::Mass(MassFeedforward { m: 8.2, ts: TS });
    std::fs::write(dir.path().join(pgnn_models::DEFAULT_FILE), model.to_json()).unwrap();
    refused("the model changed");
    assert!(fmi().try_instantiate("no folder", &guid, None).is_err());
}

/// Instantiating with `defaults` as the shipped start values: the messages of a refusal.
fn refused_with(defaults: &str) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(START_VALUES_FILE), defaults).unwrap();
    let guid = derived_guid(&builtin(), &resource_files(dir.path()).unwrap());
    match fmi().try_instantiate("bad", &guid, Some(&file_uri(dir.path()))) {
        Ok(_) => panic!("{defaults}: accepted"),
        Err(msgs) => msgs.into_iter().map(|m| m.text).collect(),
    }
}

#[test]
fn a_malformed_defaults_file_fails_instantiation_with_the_reason() {
    for (defaults, reason) in [
        ("[", "expected an object of start values by variable name"),
        ("{", "EOF while parsing"),
        (
            "{\"fb_gain\": \"high\"}",
            "`fb_gain`: \"high\" is not a value of type Real",
        ),
        (
            "{\"fb_gain\": 1, \"fb_gain\": 2}",
            "`fb_gain` is given twice",
        ),
        ("{\"gain\": 1}", "there is no variable `gain`"),
        ("{\"u\": 1}", "`u` has causality output"),
        ("{\"dither_std\": -1}", "value -1 is below min 0"),
        (
            "{\"feedforward\": 9}",
            "value 9 is not an item of Feedforward",
        ),
    ] {
        let msgs = refused_with(defaults);
        assert!(
            msgs.iter().any(|m| m.contains("malformed")
                && m.contains("defaults.json")
                && m.contains(reason)),
            "{defaults}: {msgs:?}"
        );
    }
}

/// A shipped value the table allows but the controller refuses is refused where a set
/// one is: at `fmi2ExitInitializationMode`, by name.
#[test]
fn a_shipped_feedback_the_controller_refuses_fails_initialization() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join(START_VALUES_FILE),
        "{\"fb_gain\": -1, \"fb_bandwidth\": 5}",
    )
    .unwrap();
    let guid = derived_guid(&builtin(), &resource_files(dir.path()).unwrap());
    let inst = fmi()
        .try_instantiate_logging("bad", &guid, Some(&file_uri(dir.path())), true)
        .unwrap_or_else(|m| panic!("{m:?}"));
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.get_real(vr("fb_gain")), -1.0);
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::ERROR);
    assert!(
        inst.last_error()
            .contains("invalid parameter `fb_gain` = -1: must be finite and > 0"),
        "{}",
        inst.last_error()
    );
}

/// Enumerations and other parameter types ship as their values.
#[test]
fn shipped_start_values_reach_any_parameter() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join(START_VALUES_FILE),
        "{\"trajectory\": 2, \"cycles\": 3, \"model_file\": \"x.json\", \"ts\": 2e-4}",
    )
    .unwrap();
    let guid = derived_guid(&builtin(), &resource_files(dir.path()).unwrap());
    let inst = fmi()
        .try_instantiate("starts", &guid, Some(&file_uri(dir.path())))
        .unwrap_or_else(|m| panic!("{m:?}"));
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.get_integer(vr("trajectory")), 2);
    assert_eq!(inst.get_integer(vr("cycles")), 3);
    assert_eq!(inst.get_string(vr("model_file")), "x.json");
    assert_eq!(inst.get_real(vr("ts")), 2e-4);
}
