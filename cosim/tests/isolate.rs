//! The proxy of an isolated FMU never hangs on a host process that is not one: a host
//! that exits at once, one that prints instead of greeting, one that closes its pipe and
//! stays, one of another protocol version, one that garbles or cuts a frame. Each gives
//! [`Error::Crashed`] naming the instance, the FMU and how the host ended, within seconds.
//! (The real host is tested in tests/isolated_host.rs; `pgnn fmu-host` and FMUs that crash
//! in it through the CLI in master/tests/isolate_cli.rs.)

mod common;

use std::sync::Arc;
use std::time::{Duration, Instant};

use pgnn_cosim::Error;
use pgnn_cosim::import::{InstantiateOptions, OpenOptions};
use pgnn_cosim::isolate::{HostCommand, IsolatedSlave, UnpackedFmu};

fn sh(script: &str) -> HostCommand {
    HostCommand {
        program: "/bin/sh".into(),
        args: vec!["-c".into(), script.into()],
        call_timeout: None,
    }
}

#[test]
fn a_host_that_is_not_one_is_reported_without_hanging() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let unpacked = Arc::new(UnpackedFmu::open_with(&fmu, &OpenOptions::default()).unwrap());
    let folder = unpacked.dir().to_owned();
    let cases = [
        ("exit 7", "exited with status 7"),
        (
            "echo hello; exec sleep 100",
            "its host process broke the protocol (a frame of 1819043176 bytes announced, past the 67108864-byte limit) and was then killed by signal 9 (SIGKILL)",
        ),
        (
            "exec >&-; exec sleep 100",
            "closed its pipe but did not exit, so it was killed by signal 9 (SIGKILL)",
        ),
    ];
    let file = fmu.file_name().unwrap().to_string_lossy().into_owned();
    for (script, how) in cases {
        let start = Instant::now();
        let err = IsolatedSlave::start(
            Arc::clone(&unpacked),
            "lag",
            InstantiateOptions::default(),
            &sh(script),
        )
        .unwrap_err();
        assert!(start.elapsed() < Duration::from_secs(10), "{script}");
        assert!(err.crashed(), "{err}");
        let message = err.to_string();
        assert_eq!(
            message,
            format!("FMU `lag` ({file}) crashed in its startup: {how}"),
            "{script}"
        );
        if let Error::Crashed(crash) = err {
            assert_eq!(crash.time, None);
        }
    }
    // A program that cannot be started.
    let missing = HostCommand {
        program: dir.path().join("no-such-host"),
        args: vec![],
        call_timeout: None,
    };
    let err = IsolatedSlave::start(
        Arc::clone(&unpacked),
        "lag",
        InstantiateOptions::default(),
        &missing,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("cannot start the host process"), "{err}");
    // The master's unpacked folder lives as long as the FMU does, then goes.
    assert!(folder.join("modelDescription.xml").is_file());
    drop(unpacked);
    assert!(!folder.exists());
}

/// The greeting of a host of protocol `version`, as `printf` writes it.
fn greeting(version: u8) -> String {
    format!("printf '\\012\\000\\000\\000PGNNFMUH\\{version:03o}\\000'")
}

#[test]
fn a_host_that_garbles_or_cuts_a_frame_is_reported_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let unpacked = Arc::new(UnpackedFmu::open_with(&fmu, &OpenOptions::default()).unwrap());
    let file = fmu.file_name().unwrap().to_string_lossy().into_owned();
    let cases = [
        (
            format!("{}; exec sleep 100", greeting(1)),
            "its startup: its host process broke the protocol (the host speaks protocol \
             version 1, this master 2) and was then killed by signal 9 (SIGKILL)",
        ),
        (
            format!(
                "{}; printf '\\003\\000\\000\\000\\377\\377\\377'; exec sleep 100",
                greeting(2)
            ),
            "loading its binary: its host process broke the protocol (a frame of 3 bytes \
             that is no message: ",
        ),
        (
            format!("{}; printf '\\144\\000\\000\\000abc'; exit 0", greeting(2)),
            "loading its binary: exited with status 0",
        ),
    ];
    for (script, how) in cases {
        let start = Instant::now();
        let err = IsolatedSlave::start(
            Arc::clone(&unpacked),
            "lag",
            InstantiateOptions::default(),
            &sh(&script),
        )
        .unwrap_err();
        assert!(start.elapsed() < Duration::from_secs(10), "{script}");
        assert!(err.crashed(), "{err}");
        let message = err.to_string();
        let expected = format!("FMU `lag` ({file}) crashed in {how}");
        assert!(message.starts_with(&expected), "{message}\n{expected}");
    }
}

#[test]
fn a_host_that_does_not_answer_within_the_call_timeout_is_killed() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let unpacked = Arc::new(UnpackedFmu::open_with(&fmu, &OpenOptions::default()).unwrap());
    let file = fmu.file_name().unwrap().to_string_lossy().into_owned();
    // A host that never greets: without a bound the proxy would wait for ever.
    let host = sh("exec sleep 100").with_call_timeout(Some(Duration::from_millis(300)));
    let start = Instant::now();
    let err =
        IsolatedSlave::start(unpacked, "lag", InstantiateOptions::default(), &host).unwrap_err();
    let took = start.elapsed();
    assert!(
        took >= Duration::from_millis(300) && took < Duration::from_secs(10),
        "{took:?}"
    );
    assert!(err.crashed(), "{err}");
    assert_eq!(
        err.to_string(),
        format!(
            "FMU `lag` ({file}) crashed in its startup: it did not return within the call \
             timeout of 0.3 s, so its host process was killed by signal 9 (SIGKILL)"
        )
    );
}
