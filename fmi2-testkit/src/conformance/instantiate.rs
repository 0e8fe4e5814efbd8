//! The library's exports and `fmi2Instantiate`: what it refuses (with a message when there is
//! a logger to tell), and how it reports a resources location it cannot use.

use std::ffi::CString;
use std::sync::Mutex;

use super::Subject;
use crate::{ALL_SYMBOLS, Fmi2CallbackFunctions, Fmi2Status, Fmi2Type, Message, callbacks};

/// `fmi2Instantiate` through the raw function pointer (for arguments the harness's typed
/// helpers do not pass); NULL or not, and what was logged.
fn raw_instantiate(
    s: &Subject,
    name: Option<&str>,
    fmu_type: Fmi2Type,
    guid: &str,
) -> (bool, Vec<Message>) {
    let messages = Mutex::new(Vec::new());
    let functions = callbacks(&messages);
    let name = name.map(|n| CString::new(n).unwrap());
    let guid = CString::new(guid).unwrap();
    // SAFETY: valid strings or NULL, valid callbacks that outlive the instance.
    let c = unsafe {
        (s.fmi.instantiate)(
            name.as_ref().map_or(std::ptr::null(), |n| n.as_ptr()),
            fmu_type,
            guid.as_ptr(),
            std::ptr::null(),
            &*functions,
            0,
            0,
        )
    };
    let null = c.is_null();
    if !null {
        // SAFETY: a live component, not used afterwards.
        unsafe { (s.fmi.free_instance)(c) };
    }
    (null, messages.into_inner().unwrap())
}

pub fn exports_every_fmi2_function(s: &Subject) {
    let missing: Vec<&str> = ALL_SYMBOLS
        .iter()
        .filter_map(|n| n.to_str().ok())
        .filter(|n| !s.fmi.has_symbol(n))
        .collect();
    assert!(missing.is_empty(), "missing exports: {missing:?}");
    assert_eq!(ALL_SYMBOLS.len(), 34);
    assert!(
        !s.fmi.has_symbol("fmi2NoSuchFunction"),
        "the lookup can fail"
    );
}

pub fn reports_version_2_0_and_the_default_types_platform(s: &Subject) {
    assert_eq!(s.fmi.version(), "2.0");
    assert_eq!(s.fmi.types_platform(), "default");
}

/// The FMU's own GUID with its last hex digit changed.
fn near_miss(guid: &str) -> String {
    let mut g: Vec<char> = guid.chars().collect();
    let i = g
        .iter()
        .rposition(char::is_ascii_hexdigit)
        .expect("a hex GUID");
    g[i] = if g[i] == '0' { '1' } else { '0' };
    g.into_iter().collect()
}

pub fn a_wrong_guid_returns_null_with_a_message(s: &Subject) {
    let zero = "{00000000-0000-0000-0000-000000000000}".to_owned();
    let near = near_miss(&s.fmi.guid);
    assert_ne!(near, s.fmi.guid);
    for wrong in [zero, near, String::new()] {
        let msgs = s.fmi.try_instantiate("guid", &wrong, None).unwrap_err();
        assert_eq!(msgs.len(), 1, "{msgs:?}");
        assert_eq!(msgs[0].status, Fmi2Status::ERROR);
        assert_eq!(msgs[0].category, "logStatusError");
        assert_eq!(msgs[0].instance, "guid");
        assert_eq!(
            msgs[0].text,
            format!(
                "fmi2Instantiate: GUID {wrong} does not match this FMU's GUID {}",
                s.fmi.guid
            )
        );
    }
    // A refused instantiation leaves nothing behind that stops the next one.
    s.initialized("after-null");
}

pub fn a_null_logger_or_null_callbacks_return_null(s: &Subject) {
    let guid = CString::new(s.fmi.guid.clone()).unwrap();
    let no_logger = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    for functions in [&no_logger as *const _, std::ptr::null()] {
        // SAFETY: valid strings; the callbacks are NULL or a valid struct.
        let c = unsafe {
            (s.fmi.instantiate)(
                c"nolog".as_ptr(),
                Fmi2Type::CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                functions,
                0,
                0,
            )
        };
        assert!(c.is_null());
    }
    // The same call with a logger succeeds: the NULL came from the callbacks.
    let (null, msgs) = raw_instantiate(s, Some("withlog"), Fmi2Type::CO_SIMULATION, &s.fmi.guid);
    assert!(!null, "{msgs:?}");
}

pub fn model_exchange_is_refused(s: &Subject) {
    for fmu_type in [0, 2] {
        let (null, msgs) = raw_instantiate(s, Some("me"), Fmi2Type(fmu_type), &s.fmi.guid);
        assert!(null);
        assert_eq!(msgs.len(), 1, "{msgs:?}");
        assert_eq!(
            msgs[0].text,
            format!("fmi2Instantiate: fmuType {fmu_type} is not fmi2CoSimulation (1)")
        );
    }
}

pub fn a_missing_instance_name_is_refused(s: &Subject) {
    for name in [None, Some("")] {
        let (null, msgs) = raw_instantiate(s, name, Fmi2Type::CO_SIMULATION, &s.fmi.guid);
        assert!(null, "{name:?}");
        assert_eq!(msgs.len(), 1, "{msgs:?}");
        assert_eq!(msgs[0].status, Fmi2Status::ERROR);
        assert_eq!(msgs[0].text, "fmi2Instantiate: instanceName is missing");
    }
}

pub fn percent_signs_are_escaped_for_the_printf_logger(s: &Subject) {
    let msgs = s.fmi.try_instantiate("pct", "100%s{x}", None).unwrap_err();
    assert!(
        msgs[0].raw.contains("GUID 100%%s{x} does not match"),
        "{}",
        msgs[0].raw
    );
    assert!(
        msgs[0].text.contains("GUID 100%s{x} does not match"),
        "{}",
        msgs[0].text
    );
    assert!(
        !msgs[0].raw.replace("%%", "").contains('%'),
        "no unescaped % left: {}",
        msgs[0].raw
    );
}

pub fn a_non_file_resource_uri_is_a_logged_warning(s: &Subject) {
    let uri = "http://example.org/resources";
    let quiet = s
        .fmi
        .try_instantiate("http-quiet", &s.fmi.guid, Some(uri))
        .unwrap();
    assert!(
        quiet.messages().is_empty(),
        "warnings are debug logging, off by default: {:?}",
        quiet.messages()
    );
    let inst = s
        .fmi
        .try_instantiate_logging("http", &s.fmi.guid, Some(uri), true)
        .unwrap();
    let msgs = inst.messages();
    assert_eq!(msgs.len(), 1, "{msgs:?}");
    assert_eq!(msgs[0].status, Fmi2Status::WARNING);
    assert_eq!(msgs[0].category, "logStatusWarning");
    assert_eq!(
        msgs[0].text,
        format!(
            "fmi2Instantiate: fmuResourceLocation \"{uri}\" has scheme \"http\", not file; no resources"
        )
    );
}
