//! An exported controller through the C API: the GUID derived from the built-in one and
//! the resources folder is accepted only while the folder holds exactly what was
//! exported, and `resources/defaults.json` gives the feedback start values (at
//! instantiation and after a reset), a malformed one failing instantiation with the reason.

mod common;

use std::path::Path;

use common::{fmi, guid as builtin, vr};
use fmi2_testkit::{Fmi2Status, file_uri};
use pgnn_models::FeedforwardModel;
use pgnn_models::shipped::{ControllerDefaults, DEFAULTS_FILE, derived_guid, resource_files};
use pgnn_physics::feedforward::MassFeedforward;
use pgnn_physics::params::TS;

const SHIPPED: ControllerDefaults = ControllerDefaults {
    fb_gain: 2_105.547_206_6,
    fb_bandwidth: 4.5,
};

/// A resources folder as an export writes it: a model and the defaults.
fn exported(dir: &Path) -> String {
    let model = FeedforwardModel::Mass(MassFeedforward { m: 8.1, ts: TS });
    std::fs::write(dir.join(pgnn_models::DEFAULT_FILE), model.to_json()).unwrap();
    std::fs::write(dir.join(DEFAULTS_FILE), SHIPPED.to_json()).unwrap();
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
    assert_eq!(inst.get_real(vr("fb_gain")), SHIPPED.fb_gain);
    assert_eq!(inst.get_real(vr("fb_bandwidth")), SHIPPED.fb_bandwidth);
    // A set before initialization still wins, and a reset brings the shipped value back.
    assert_eq!(inst.set_real(&[(vr("fb_gain"), 3000.0)]), Fmi2Status::OK);
    assert_eq!(inst.get_real(vr("fb_gain")), 3000.0);
    assert_eq!(inst.reset(), Fmi2Status::OK);
    enter();
    assert_eq!(inst.get_real(vr("fb_gain")), SHIPPED.fb_gain);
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

#[test]
fn a_malformed_defaults_file_fails_instantiation_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join(DEFAULTS_FILE),
        "{\"fb_gain\": -1, \"fb_bandwidth\": 5}",
    )
    .unwrap();
    let guid = derived_guid(&builtin(), &resource_files(dir.path()).unwrap());
    let msgs = match fmi().try_instantiate("bad", &guid, Some(&file_uri(dir.path()))) {
        Ok(_) => panic!("accepted"),
        Err(msgs) => msgs,
    };
    assert!(
        msgs.iter()
            .any(|m| m.text.contains("malformed") && m.text.contains("fb_gain = -1")),
        "{msgs:?}"
    );
}
