//! `pgnn simulate` and `pgnn batch` with careless and hostile input (docs/hostile_input.md):
//! every refusal comes before any output is touched, with a clear message and exit code;
//! the previous results survive every failure; a signal ends the run after a whole row;
//! no unpacked folder is left behind; nothing outside is read.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::{chain_ssp, names, pgnn, pgnn_in, s, two_lag_ssp};
use untrusted_input::craft::{RawEntry, raw_zip};

const PREVIOUS: &str = "time,src.y\n0.0,42.0\n";

/// Runs `pgnn simulate <ssp> <args> --out <dir>/run.csv` over a previous `run.csv` and
/// checks it failed with `code` and `message`, leaving `run.csv` and the folder as they
/// were, and the temporary folder empty.
fn refused_before_output(dir: &Path, ssp: &Path, args: &[&str], code: i32, message: &str) {
    let out = dir.join("run.csv");
    std::fs::write(&out, PREVIOUS).unwrap();
    let before = names(dir);
    let tmp = tempfile::tempdir().unwrap();
    let mut all = vec!["simulate", s(ssp)];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", s(&out)]);
    let o = pgnn_in(tmp.path(), &all);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(
        stderr.contains(message),
        "{args:?}: {message:?} not in {stderr}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), PREVIOUS, "{args:?}");
    assert_eq!(names(dir), before, "{args:?}: files appeared");
    assert!(
        names(tmp.path()).is_empty(),
        "{args:?}: left {:?}",
        names(tmp.path())
    );
}

#[test]
fn bad_arguments_and_systems_are_refused_before_the_output_is_touched() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let d = dir.path();
    refused_before_output(
        d,
        &ssp,
        &["--step", "0"],
        2,
        "0 is not a positive finite number",
    );
    refused_before_output(
        d,
        &ssp,
        &["--step", "nan"],
        2,
        "NaN is not a positive finite number",
    );
    refused_before_output(d, &ssp, &["--decimation", "0"], 2, "0 is not in 1..");
    refused_before_output(
        d,
        &ssp,
        &["--start-time", "1", "--stop-time", "0.5"],
        1,
        "the stop time 0.5 must be finite and not before the start time 1",
    );
    refused_before_output(
        d,
        &ssp,
        &["--step", "1e300"],
        1,
        "the step 1e300 s does not fit between the start time 0.0 s and the stop time 1.0 s: no communication step",
    );
    refused_before_output(
        d,
        &ssp,
        &["--start-time", "1e12", "--stop-time", "1000000000001"],
        1,
        "is lost to rounding",
    );
    refused_before_output(
        d,
        &ssp,
        &["--set", "src.T=abc"],
        1,
        "invalid value \"abc\" for src.T",
    );
    refused_before_output(
        d,
        &ssp,
        &["--set", "nope.T=1"],
        1,
        "no component named \"nope\"",
    );
    refused_before_output(
        d,
        &ssp,
        &["--record", "src.nope"],
        1,
        "src has no variable \"nope\"",
    );
    let looped = two_lag_ssp(
        d,
        "Loop",
        &[(("src", "z"), ("dst", "u")), (("dst", "z"), ("src", "u"))],
    );
    refused_before_output(
        d,
        &looped,
        &[],
        1,
        "algebraic loop through direct feedthrough",
    );
}

#[test]
fn the_output_may_not_be_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let bytes = std::fs::read(&ssp).unwrap();
    let o = pgnn(&["simulate", s(&ssp), "--out", s(&ssp)]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("is an input of the run") && stderr.contains("refusing to overwrite it"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&ssp).unwrap(), bytes);
    let fmu = dir.path().join("FirstOrder.fmu");
    let folder = dir.path().join("unpacked");
    std::fs::create_dir(&folder).unwrap();
    // An .ssd beside the FMU, the FMU named as --out.
    let ssd = folder.join("Sys.ssd");
    let xml = pgnn_cosim::ssp::SspSource::open(&ssp)
        .unwrap()
        .ssd
        .to_xml()
        .unwrap();
    std::fs::write(
        &ssd,
        xml.replace("resources/FirstOrder.fmu", "FirstOrder.fmu"),
    )
    .unwrap();
    std::fs::copy(&fmu, folder.join("FirstOrder.fmu")).unwrap();
    let inner = folder.join("FirstOrder.fmu");
    let fmu_bytes = std::fs::read(&inner).unwrap();
    let o = pgnn(&["simulate", s(&ssd), "--out", s(&inner)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is an input of the run"));
    assert_eq!(std::fs::read(&inner).unwrap(), fmu_bytes);
}

#[test]
fn a_successful_run_replaces_the_previous_results_whole() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    std::fs::write(&out, PREVIOUS).unwrap();
    let o = pgnn(&[
        "simulate",
        s(&ssp),
        "--step",
        "0.01",
        "--stop-time",
        "1",
        "--quiet",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 1 + 101);
    // No temporary or partial file is left beside it.
    assert_eq!(
        names(dir.path()),
        ["Chain.ssp", "FirstOrder.fmu", "first_order.so", "run.csv"]
    );
    use std::os::unix::fs::PermissionsExt;
    let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
    assert_eq!(
        mode & 0o044,
        0o044,
        "readable as an ordinary file: {mode:o}"
    );
}

#[test]
fn batch_set_names_must_be_unique_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let sets = dir.path().join("sets.csv");
    std::fs::write(&sets, "name,src.u\nlow,1\nhigh,2\nlow,3\n").unwrap();
    let out_dir = dir.path().join("results");
    let o = pgnn(&[
        "batch",
        "run",
        s(&ssp),
        "--sets",
        s(&sets),
        "--out-dir",
        s(&out_dir),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("rows 1 and 3 are both named \"low\"; set names must be unique"),
        "{stderr}"
    );
    assert!(!out_dir.exists());
}

/// `pgnn batch run <ssp> --sets <sets> --out-dir <dir>/results <args>` refused with exit 1 and
/// `message`, within 5 s (a sets file that blocked would hang it), nothing written.
fn batch_refused(dir: &Path, sets: &Path, args: &[&str], message: &str) {
    let ssp = chain_ssp(dir);
    let out_dir = dir.join("results");
    let mut all = vec![
        "batch",
        "run",
        s(&ssp),
        "--sets",
        s(sets),
        "--out-dir",
        s(&out_dir),
    ];
    all.extend_from_slice(args);
    let started = Instant::now();
    let o = pgnn(&all);
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{args:?}: blocked"
    );
    assert_eq!(o.status.code(), Some(1), "{args:?}");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains(message), "{message:?} not in {stderr}");
    assert!(!out_dir.exists(), "{args:?}");
}

#[test]
fn a_fifo_or_an_oversize_sets_file_is_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("sets.fifo");
    untrusted_input::craft::fifo(&fifo);
    batch_refused(dir.path(), &fifo, &[], "is a FIFO, not a regular file");

    // 2 KiB of sound sets: refused under `--max-text-size 1K`, naming the limit and the
    // flag, and read under the default (the run itself is not this test's concern).
    let sets = dir.path().join("sets.csv");
    let mut text = String::from("name,src.u\n");
    for i in 0.. {
        if text.len() >= 2048 {
            break;
        }
        text.push_str(&format!("set{i},{i}\n"));
    }
    std::fs::write(&sets, &text).unwrap();
    batch_refused(
        dir.path(),
        &sets,
        &["--max-text-size", "1K"],
        "past the max-text-size limit of 1 KiB (raise it with --max-text-size)",
    );
    // A sparse file of 65 MiB: past the default limit, refused by its size, not read.
    let huge = dir.path().join("huge.csv");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    batch_refused(
        dir.path(),
        &huge,
        &[],
        "past the max-text-size limit of 64 MiB (raise it with --max-text-size)",
    );
}

#[test]
fn the_input_csv_honours_max_text_size() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::c_fmu(dir.path());
    let csv = dir.path().join("in.csv");
    let mut text = String::from("time,u\n");
    for i in 0..400 {
        text.push_str(&format!("{},{}\n", f64::from(i) * 0.0025, i % 3));
    }
    assert!(text.len() >= 2048, "{}", text.len());
    std::fs::write(&csv, &text).unwrap();
    refused_before_output(
        dir.path(),
        &fmu,
        &[
            "--input",
            s(&csv),
            "--max-text-size",
            "1K",
            "--step",
            "0.01",
        ],
        1,
        "past the max-text-size limit of 1 KiB (raise it with --max-text-size)",
    );
    // Within the flag's limit the same file drives the run.
    let out = dir.path().join("run.csv");
    let o = pgnn(&[
        "simulate",
        s(&fmu),
        "--input",
        s(&csv),
        "--max-text-size",
        "1M",
        "--step",
        "0.01",
        "--stop-time",
        "1",
        "--quiet",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 102);
}

/// A long run of the chain in the background, with `TMPDIR` at `tmp`.
fn long_run(ssp: &Path, out: &Path, tmp: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .env("TMPDIR", tmp)
        .args([
            "simulate",
            s(ssp),
            "--step",
            "1e-5",
            "--stop-time",
            "1e4",
            "--quiet",
        ])
        .args(["--record", "src.y", "--record", "dst.u", "--out", s(out)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The temporary result file beside `out`, once it holds `rows` rows.
fn wait_for_rows(dir: &Path, rows: usize) -> std::path::PathBuf {
    let start = Instant::now();
    loop {
        let temp = names(dir)
            .into_iter()
            .find(|n| n.starts_with(".run.csv.") && n.ends_with(".tmp"));
        if let Some(t) = temp {
            let p = dir.join(t);
            if std::fs::read_to_string(&p).is_ok_and(|x| x.lines().count() > rows) {
                return p;
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no rows: {:?}",
            names(dir)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Every line of a result file is a whole row of three numbers (or the header).
fn whole_rows(text: &str) -> usize {
    assert!(
        text.ends_with('\n'),
        "a torn last row: {:?}",
        &text[text.len().saturating_sub(80)..]
    );
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time,src.y,dst.u"));
    let mut n = 0;
    for line in lines {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 3, "{line}");
        n += 1;
    }
    n
}

fn kill(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

#[test]
fn sigint_and_sigterm_end_the_run_after_a_whole_row_and_clean_up() {
    for (signal, code, name) in [("-INT", 130, "SIGINT"), ("-TERM", 143, "SIGTERM")] {
        let dir = tempfile::tempdir().unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let ssp = chain_ssp(dir.path());
        let out = dir.path().join("run.csv");
        std::fs::write(&out, PREVIOUS).unwrap();
        let child = long_run(&ssp, &out, tmp.path());
        wait_for_rows(dir.path(), 1000);
        assert!(!names(tmp.path()).is_empty(), "the run unpacks into TMPDIR");
        kill(&child, signal);
        let o = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{stderr}");
        assert!(
            stderr.contains(&format!("interrupted by {name}")),
            "{stderr}"
        );
        let partial = dir.path().join("run.csv.partial");
        assert!(stderr.contains(s(&partial)), "{stderr}");
        let rows = whole_rows(&std::fs::read_to_string(&partial).unwrap());
        assert!(rows > 1000, "{rows}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), PREVIOUS);
        assert!(names(tmp.path()).is_empty(), "left {:?}", names(tmp.path()));
    }
}

#[test]
fn a_killed_run_leaves_whole_rows_only() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    let mut child = long_run(&ssp, &out, tmp.path());
    let temp = wait_for_rows(dir.path(), 1000);
    // Two more flush intervals, then the hardest stop there is.
    std::thread::sleep(Duration::from_millis(600));
    kill(&child, "-KILL");
    child.wait().unwrap();
    let rows = whole_rows(&std::fs::read_to_string(&temp).unwrap());
    assert!(rows > 1000, "{rows}");
    assert!(!out.exists());
}

#[test]
fn archive_limits_and_links_are_refused_with_the_flag_to_raise_them() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    refused_before_output(
        dir.path(),
        &ssp,
        &["--max-unpacked-size", "4K"],
        1,
        "past the max-unpacked-size limit of 4 KiB (raise it with --max-unpacked-size)",
    );
    refused_before_output(
        dir.path(),
        &ssp,
        &["--max-unpacked-size", "lots"],
        2,
        "is not a size",
    );
    // An SSP whose FMU links its binary to one outside: refused, nothing loaded.
    let so = dir.path().join("first_order.so");
    let evil_fmu = raw_zip(&[
        RawEntry::file(
            "modelDescription.xml",
            &std::fs::read(common::c_dir().join("modelDescription.xml")).unwrap(),
        ),
        RawEntry::symlink("binaries/linux64/first_order.so", s(&so)),
    ]);
    let ssd = pgnn_cosim::ssp::SspSource::open(&ssp)
        .unwrap()
        .ssd
        .to_xml()
        .unwrap();
    let evil = dir.path().join("Evil.ssp");
    std::fs::write(
        &evil,
        raw_zip(&[
            RawEntry::file("SystemStructure.ssd", ssd.as_bytes()),
            RawEntry::file("resources/FirstOrder.fmu", &evil_fmu),
        ]),
    )
    .unwrap();
    refused_before_output(
        dir.path(),
        &evil,
        &[],
        1,
        "entry \"binaries/linux64/first_order.so\" refused: it is a symbolic link",
    );
    // An FMU given where the SSP goes (named .ssp: a `.fmu` is run on its own).
    let fmu = dir.path().join("FirstOrder.ssp");
    std::fs::copy(dir.path().join("FirstOrder.fmu"), &fmu).unwrap();
    refused_before_output(
        dir.path(),
        &fmu,
        &[],
        1,
        "is not an SSP system: it holds a modelDescription.xml and no SystemStructure.ssd, so it is an FMU",
    );
}

#[test]
fn an_interrupted_batch_keeps_each_sets_rows_and_cleans_up() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let sets = dir.path().join("sets.csv");
    std::fs::write(&sets, "name,src.u\na,1\nb,2\nc,3\n").unwrap();
    let out_dir = dir.path().join("results");
    let child = Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .env("TMPDIR", tmp.path())
        .args([
            "batch",
            "run",
            s(&ssp),
            "--sets",
            s(&sets),
            "--out-dir",
            s(&out_dir),
        ])
        .args(["--step", "1e-5", "--stop-time", "1e4", "--record", "src.y"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !out_dir.exists() || !names(&out_dir).iter().any(|n| n.ends_with(".tmp")) {
        assert!(start.elapsed() < Duration::from_secs(30));
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(300));
    kill(&child, "-INT");
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted by SIGINT"), "{stderr}");
    // Every set is in summary.csv as interrupted (each ran in a child process, which the
    // batch passed the signal to).
    let summary = std::fs::read_to_string(out_dir.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 1 + 3, "{summary}");
    assert!(
        summary.lines().skip(1).all(|l| l.contains(",interrupted,")),
        "{summary}"
    );
    let files: Vec<String> = names(&out_dir)
        .into_iter()
        .filter(|n| n != "summaries" && n != "summary.csv")
        .collect();
    assert!(
        files.iter().all(|n| n.ends_with(".csv.partial")),
        "{files:?}"
    );
    for f in &files {
        let text = std::fs::read_to_string(out_dir.join(f)).unwrap();
        assert!(
            text.starts_with("time,src.y\n") && text.ends_with('\n'),
            "{f}"
        );
    }
    // The sets not started when the signal came are reported as not run.
    assert!(
        files.len() == 3 || stderr.contains("not run: the batch was interrupted"),
        "{files:?}: {stderr}"
    );
    assert!(names(tmp.path()).is_empty(), "left {:?}", names(tmp.path()));
}
