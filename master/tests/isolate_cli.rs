//! `pgnn simulate --isolate`: every FMU instance in a child process. A C test FMU that
//! segfaults, aborts or calls `_exit(3)` mid-run (tests/plants/crasher, its parameter
//! crash_mode selecting how) fails the run with a message naming the FMU, the time and
//! the signal or status, exit code 4, and the partial CSV holds every completed step;
//! without `--isolate` the same FMU kills the master. A normal system gives the same
//! results isolated as in process, byte for byte.

mod common;

use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{c_fmu, chain_ssp, crasher_fmu, lag, names, pgnn, pgnn_in, s};
use pgnn_cosim::ValueType;
use pgnn_cosim::ssp::model::{Component, Connectors, DefaultExperiment};
use pgnn_cosim::ssp::{ConnectorKind, SspConnection, SspConnector, SystemStructure, write_ssp};

/// `dir/Crash.ssp`: the lag `src` driving the crasher `plant` (src.y -> plant.u).
fn crash_ssp(dir: &Path) -> PathBuf {
    let lag_fmu = c_fmu(dir);
    let crasher = crasher_fmu(dir);
    let plant = Component {
        name: "plant".into(),
        source: "resources/Crasher.fmu".into(),
        connectors: Connectors {
            connectors: vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
            ],
        },
        ..Default::default()
    };
    let mut ssd = SystemStructure::new("Crash");
    ssd.system.elements.components = vec![lag("src"), plant];
    ssd.system.connections.connections = vec![SspConnection::new(("src", "y"), ("plant", "u"))];
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(0.3),
    });
    let ssp = dir.join("Crash.ssp");
    write_ssp(
        &ssp,
        &ssd,
        &[
            ("resources/FirstOrder.fmu", &lag_fmu),
            ("resources/Crasher.fmu", &crasher),
        ],
    )
    .unwrap();
    ssp
}

/// The arguments of a run of `ssp` that crashes (mode 1..=3) in the step from 0.123 s.
fn crash_run(ssp: &Path, out: &Path, mode: u8, isolate: bool) -> Vec<String> {
    let mut args: Vec<String> = [
        "simulate",
        s(ssp),
        "--step",
        "1e-3",
        "--set",
        "src.u=2",
        "--set",
        &format!("plant.crash_mode={mode}"),
        "--set",
        "plant.crash_at=0.1235",
        "--record",
        "src.y",
        "--record",
        "plant.y",
        "--record",
        "plant.steps",
        "--quiet",
        "--out",
        s(out),
    ]
    .iter()
    .map(|a| (*a).to_owned())
    .collect();
    if isolate {
        args.push("--isolate".into());
    }
    args
}

fn run_in(tmp: &Path, args: &[String]) -> std::process::Output {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    pgnn_in(tmp, &args)
}

#[test]
fn a_crashing_fmu_is_named_with_time_and_signal_and_the_csv_keeps_every_step() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = crash_ssp(dir.path());
    let cases = [
        (1, "killed by signal 11 (SIGSEGV)", "segfaulting"),
        (2, "killed by signal 6 (SIGABRT", "aborting"),
        (3, "exited with status 3", "calling _exit(3)"),
    ];
    for (mode, exit, what) in cases {
        let tmp = tempfile::tempdir().unwrap();
        let out = dir.path().join(format!("run{mode}.csv"));
        std::fs::write(&out, "the previous results\n").unwrap();
        let o = run_in(tmp.path(), &crash_run(&ssp, &out, mode, true));
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(4), "mode {mode}: {stderr}");
        let message =
            format!("FMU `plant` (Crasher.fmu) crashed at t = 0.123 s in fmi2DoStep: {exit}");
        assert!(stderr.contains(&message), "{message:?} missing in {stderr}");
        // The FMU's last words reach the master's logger (echoed as they arrive) and the
        // message.
        let said = format!("{what} at t = 0.123 as crash_mode {mode} asks");
        assert!(
            stderr.contains(&format!("[plant] fmi2Warning logStatusWarning: {said}")),
            "{stderr}"
        );
        assert!(
            stderr.contains(&format!(
                "the FMU logged: [fmi2Warning logStatusWarning] {said}"
            )),
            "{stderr}"
        );
        // Every completed step is in the partial CSV, whole; the previous results stay.
        let partial = dir.path().join(format!("run{mode}.csv.partial"));
        assert!(
            stderr.contains(&format!(
                "the rows recorded before that are in {}",
                partial.display()
            )),
            "{stderr}"
        );
        let text = std::fs::read_to_string(&partial).unwrap();
        assert!(text.ends_with('\n'));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time,src.y,plant.y,plant.steps");
        assert_eq!(lines.len(), 1 + 124, "rows of t = 0 ..= 0.123");
        for (n, line) in lines[1..].iter().enumerate() {
            let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(f.len(), 4, "{line}");
            assert!((f[0] - n as f64 * 1e-3).abs() < 1e-12, "{line}");
            assert_eq!(f[3], n as f64, "{line}");
            let exact = 2.0 * (1.0 - (-f[0] / 0.1).exp());
            assert!((f[1] - exact).abs() < 1e-12, "{line}");
        }
        assert_eq!(
            std::fs::read_to_string(&out).unwrap(),
            "the previous results\n"
        );
        // The master removed every unpacked folder (the SSP's and the FMUs').
        assert_eq!(names(tmp.path()), Vec::<String>::new(), "mode {mode}");
    }
}

#[test]
fn a_hanging_fmu_is_killed_after_the_call_timeout_and_the_csv_keeps_every_step() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = crash_ssp(dir.path());
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("hang.csv");
    let mut args = crash_run(&ssp, &out, 4, true);
    args.extend(["--call-timeout".into(), "0.5".into()]);
    let start = std::time::Instant::now();
    let o = run_in(tmp.path(), &args);
    let took = start.elapsed();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(
        took.as_secs_f64() < 20.0 && took.as_secs_f64() >= 0.5,
        "{took:?}"
    );
    let message = "FMU `plant` (Crasher.fmu) crashed at t = 0.123 s in fmi2DoStep: it did not \
                   return within the call timeout of 0.5 s, so its host process was killed by \
                   signal 9 (SIGKILL)";
    assert!(stderr.contains(message), "{message:?} missing in {stderr}");
    assert!(
        stderr.contains("hanging at t = 0.123 as crash_mode 4 asks"),
        "{stderr}"
    );
    let partial = dir.path().join("hang.csv.partial");
    let text = std::fs::read_to_string(&partial).unwrap();
    assert_eq!(text.lines().count(), 1 + 124, "rows of t = 0 ..= 0.123");
    assert_eq!(names(tmp.path()), Vec::<String>::new());
    // --call-timeout bounds isolated FMUs only.
    let mut in_process = crash_run(&ssp, &out, 0, false);
    in_process.extend(["--call-timeout".into(), "1".into()]);
    let o = run_in(tmp.path(), &in_process);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("--isolate"));
}

#[test]
fn without_isolate_a_crashing_fmu_kills_the_master() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = crash_ssp(dir.path());
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.csv");
    let o = run_in(tmp.path(), &crash_run(&ssp, &out, 1, false));
    // The documented limit of in-process FMUs: the master dies of the FMU's signal with no
    // message of its own, and leaves its unpacked folders.
    assert_eq!(o.status.signal(), Some(11), "{o:?}");
    assert!(!String::from_utf8_lossy(&o.stderr).contains("pgnn: error"));
    assert!(!names(tmp.path()).is_empty());
}

/// `pgnn simulate` once in process and once isolated with the same arguments; the two
/// CSVs.
fn both_ways(dir: &Path, args: &[&str]) -> (Vec<u8>, Vec<u8>) {
    let mut csvs = Vec::new();
    for (i, isolate) in [false, true].into_iter().enumerate() {
        let out = dir.join(format!("out{i}.csv"));
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--quiet", "--out", s(&out)]);
        if isolate {
            all.push("--isolate");
        }
        let o = pgnn(&all);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        csvs.push(std::fs::read(&out).unwrap());
    }
    let isolated = csvs.pop().unwrap();
    (csvs.pop().unwrap(), isolated)
}

#[test]
fn isolated_results_equal_in_process_results_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    for algorithm in ["gauss-seidel", "jacobi"] {
        let (in_process, isolated) = both_ways(
            dir.path(),
            &[
                "simulate",
                s(&ssp),
                "--step",
                "1e-3",
                "--algorithm",
                algorithm,
                "--set",
                "src.u=2",
                "--set",
                "src.T=0.05",
                "--set",
                "dst.k=0.7",
                "--record",
                "src.y",
                "--record",
                "src.z",
                "--record",
                "dst.y",
                "--record",
                "dst.z",
                "--record",
                "dst.steps",
            ],
        );
        assert_eq!(
            String::from_utf8_lossy(&in_process).lines().count(),
            1 + 1001
        );
        assert!(in_process == isolated, "{algorithm}: the CSVs differ");
    }
    // A single FMU (fmpy's way), every output, with a String one whose value is not a
    // path: the label parameter is not recorded, so record steps and y.
    let fmu = dir.path().join("FirstOrder.fmu");
    let (in_process, isolated) = both_ways(
        dir.path(),
        &[
            "simulate",
            s(&fmu),
            "--step",
            "0.01",
            "--set",
            "u=-3.5",
            "--record",
            "y",
            "--record",
            "steps",
        ],
    );
    assert_eq!(
        String::from_utf8_lossy(&in_process).lines().count(),
        1 + 101
    );
    assert!(in_process == isolated, "single FMU: the CSVs differ");
}

#[test]
fn an_fmu_error_reads_the_same_isolated_as_in_process() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    let mut messages = Vec::new();
    for isolate in [false, true] {
        let mut args = vec![
            "simulate",
            s(&ssp),
            "--step",
            "0.01",
            "--set",
            "dst.fail_at=0.5",
            "--quiet",
            "--out",
            s(&out),
        ];
        if isolate {
            args.push("--isolate");
        }
        let o = pgnn(&args);
        // An fmi2Error is a failure of the FMU, not a crash: exit 1, as in process.
        assert_eq!(o.status.code(), Some(1));
        messages.push(String::from_utf8_lossy(&o.stderr).into_owned());
        let partial = dir.path().join("run.csv.partial");
        assert_eq!(
            std::fs::read_to_string(&partial).unwrap().lines().count(),
            1 + 51
        );
        std::fs::remove_file(partial).unwrap();
    }
    assert!(messages[0].contains("fmi2Error"), "{}", messages[0]);
    assert_eq!(messages[0], messages[1]);
}

/// The proxy against the in-process instance, call by call, with the real host (`pgnn
/// fmu-host`): values equal, and a set that fails in step mode (sent without waiting for
/// its answer) is the error of the next call, with the in-process message.
#[test]
fn the_proxy_answers_call_by_call_as_the_in_process_instance() {
    use pgnn_cosim::Slave;
    use pgnn_cosim::import::{Fmu, InstantiateOptions, OpenOptions};
    use pgnn_cosim::isolate::{HostCommand, IsolatedSlave, UnpackedFmu};
    use std::sync::Arc;

    let dir = tempfile::tempdir().unwrap();
    let fmu = crasher_fmu(dir.path());
    let in_process = Fmu::open(&fmu).unwrap();
    let host = HostCommand {
        program: env!("CARGO_BIN_EXE_pgnn").into(),
        args: vec!["fmu-host".into()],
        call_timeout: None,
    };
    let unpacked = Arc::new(UnpackedFmu::open_with(&fmu, &OpenOptions::default()).unwrap());
    let mut slaves: Vec<Box<dyn Slave>> = vec![
        Box::new(in_process.instantiate("plant").unwrap()),
        Box::new(
            IsolatedSlave::start(unpacked, "plant", InstantiateOptions::default(), &host).unwrap(),
        ),
    ];
    let mut ys = Vec::new();
    let mut errors = Vec::new();
    for (i, slave) in slaves.iter_mut().enumerate() {
        slave.setup_experiment(0.0, Some(1.0)).unwrap();
        slave.enter_initialization_mode().unwrap();
        slave.set_real(&[2], &[0.75]).unwrap();
        slave.exit_initialization_mode().unwrap();
        let mut y = [0.0; 2];
        let mut steps = [0];
        for k in 0..10 {
            slave.set_real(&[0], &[0.1 * f64::from(k)]).unwrap();
            slave.do_step(f64::from(k) * 0.01, 0.01).unwrap();
            // Twice: the second answered from the values fetched with the step.
            slave.get_real(&[1, 2], &mut y).unwrap();
            slave.get_real(&[1, 2], &mut y).unwrap();
            slave.get_integer(&[1], &mut steps).unwrap();
            ys.push((y, steps));
        }
        // crash_at cannot be set after initialization: fmi2Error, with the FMU's reason.
        let failed = slave.set_real(&[2], &[0.2]);
        let error = match failed {
            Err(e) if i == 0 => e,
            // Isolated: the set's answer comes with the next call.
            Ok(()) if i == 1 => slave.do_step(0.1, 0.01).unwrap_err(),
            other => panic!("slave {i}: {other:?}"),
        };
        errors.push(error.to_string());
    }
    assert_eq!(ys.len(), 20);
    assert_eq!(ys[..10], ys[10..]);
    assert_eq!(ys[9].1, [10]);
    assert!(
        errors[0].contains("fmi2SetReal(crash_at) returned fmi2Error")
            && errors[0].contains("cannot be set now"),
        "{}",
        errors[0]
    );
    assert_eq!(errors[0], errors[1]);
}

/// The host processes of a running master (its children).
fn children(pid: u32) -> Vec<u32> {
    std::fs::read_to_string(format!("/proc/{pid}/task/{pid}/children"))
        .unwrap_or_default()
        .split_whitespace()
        .map(|p| p.parse().unwrap())
        .collect()
}

#[test]
fn sigint_ends_an_isolated_run_after_a_whole_row_and_ends_its_hosts() {
    use std::process::Stdio;
    use std::time::{Duration, Instant};

    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .env("TMPDIR", tmp.path())
        .args(["simulate", s(&ssp), "--step", "1e-3", "--stop-time", "1e6"])
        .args([
            "--record",
            "src.y",
            "--record",
            "dst.y",
            "--quiet",
            "--isolate",
        ])
        .args(["--out", s(&out)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Rows on disk (whole rows are flushed at least every 250 ms): the run is stepping.
    let start = Instant::now();
    loop {
        let rows = names(dir.path())
            .into_iter()
            .filter(|n| n.starts_with(".run.csv.") && n.ends_with(".tmp"))
            .filter_map(|n| std::fs::read_to_string(dir.path().join(n)).ok())
            .map(|t| t.lines().count())
            .max()
            .unwrap_or(0);
        if rows > 100 {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(30), "no rows");
        std::thread::sleep(Duration::from_millis(50));
    }
    let hosts = children(child.id());
    assert_eq!(hosts.len(), 2, "one host process per FMU instance");
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    // The hosts are in their own process group: the signal reached the master only, which
    // ended the run as without --isolate.
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted by SIGINT"), "{stderr}");
    assert!(!stderr.contains("crashed"), "{stderr}");
    let text = std::fs::read_to_string(dir.path().join("run.csv.partial")).unwrap();
    assert!(text.ends_with('\n'));
    assert!(text.lines().count() > 100);
    for line in text.lines().skip(1) {
        assert_eq!(
            line.split(',').filter(|x| x.parse::<f64>().is_ok()).count(),
            3
        );
    }
    for host in hosts {
        assert!(
            !Path::new(&format!("/proc/{host}")).exists(),
            "host {host} outlived the master"
        );
    }
    assert_eq!(names(tmp.path()), Vec::<String>::new());
}
