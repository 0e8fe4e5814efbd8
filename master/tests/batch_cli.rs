//! `pgnn batch` end to end: crash containment (every set in its own process, a crash,
//! abort, error or hang fails that set only), shards that together equal one run byte
//! for byte, summaries, `batch gather`, `batch plot` and `--resume`.

mod common;

use std::path::Path;

use common::{chain_ssp, crasher_fmu, names, pgnn_in, s};

/// The rows of a CSV file, by header name.
fn table(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn a_crashing_aborting_failing_or_hanging_set_fails_alone() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let fmu = crasher_fmu(dir.path());
    let sets = dir.path().join("sets.csv");
    std::fs::write(
        &sets,
        "name,k,crash_mode,crash_at\n\
         first,2,0,-1\n\
         segv,1,1,0.55\n\
         abort,1,2,0.35\n\
         hang,1,4,0.25\n\
         error,1,5,0.45\n\
         last,3,0,-1\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let args = [
        "batch",
        "run",
        s(&fmu),
        "--sets",
        s(&sets),
        "--out-dir",
        s(&out),
        "--step",
        "0.1",
        "--timeout",
        "2",
        "--summary",
        "y:final,mean,maxabs",
    ];
    let o = pgnn_in(tmp.path(), &args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("4 of 6 runs failed"), "{stderr}");
    let rows = table(&out.join("summary.csv"));
    let by_name = |n: &str| rows.iter().find(|r| r["name"] == n).unwrap();
    // The order of the sets file; the FMU's variables named bare.
    let order: Vec<&str> = rows.iter().map(|r| r["name"].as_str()).collect();
    assert_eq!(order, ["first", "segv", "abort", "hang", "error", "last"]);
    let status = |n: &str| (by_name(n)["status"].clone(), by_name(n)["reason"].clone());
    assert_eq!(status("first"), ("ok".into(), String::new()));
    assert_eq!(
        status("segv"),
        ("crashed".into(), "killed by SIGSEGV (signal 11)".into())
    );
    assert!(
        status("abort")
            .1
            .starts_with("killed by SIGABRT (signal 6)")
    );
    assert_eq!(status("abort").0, "crashed");
    assert_eq!(
        status("hang"),
        (
            "timeout".into(),
            "no result after the timeout of 2 s: killed".into()
        )
    );
    assert_eq!(status("error").0, "failed");
    assert!(
        status("error").1.contains("failing at t = 0.4"),
        "{:?}",
        status("error")
    );
    // y = k t at t = 0, 0.1, ..., 1: final k, mean k/2, largest |y| k.
    for (name, k) in [("first", 2.0), ("last", 3.0)] {
        let r = by_name(name);
        let value = |c: &str| r[c].parse::<f64>().unwrap();
        assert!((value("y:final") - k).abs() < 1e-12, "{r:?}");
        assert!((value("y:mean") - k / 2.0).abs() < 1e-12, "{r:?}");
        assert!((value("y:maxabs") - k).abs() < 1e-12, "{r:?}");
        assert!(value("wall_time_s") >= 0.0);
        assert_eq!(
            std::fs::read_to_string(out.join(format!("{name}.csv")))
                .unwrap()
                .lines()
                .count(),
            1 + 11
        );
    }
    assert_eq!(by_name("segv")["y:final"], "");
    // Each failed set's rows are kept, whole, under the name the message gives; nothing
    // temporary is left, in the output folder or in TMPDIR.
    let files = names(&out);
    for name in ["segv", "abort", "hang", "error"] {
        let partial = format!("{name}.csv.partial");
        assert!(files.contains(&partial), "{files:?}");
        let text = std::fs::read_to_string(out.join(&partial)).unwrap();
        assert!(
            text.starts_with("time,y,steps\n") && text.ends_with('\n'),
            "{name}: {text}"
        );
        assert!(text.lines().skip(1).all(|l| l.split(',').count() == 3));
    }
    // The error run flushed every row before its failure at t = 0.4.
    let error_rows = std::fs::read_to_string(out.join("error.csv.partial")).unwrap();
    assert_eq!(error_rows.lines().count(), 1 + 5, "{error_rows}");
    assert!(!files.iter().any(|f| f.starts_with('.')), "{files:?}");
    assert!(names(tmp.path()).is_empty(), "left {:?}", names(tmp.path()));

    // A rerun with --resume runs only the four that have no result.
    let mut again = args.to_vec();
    again.push("--resume");
    let o = pgnn_in(tmp.path(), &again);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("2 sets kept from an earlier run"),
        "{stdout}"
    );
    assert!(stdout.contains("4 runs (4 failed)"), "{stdout}");
    assert_eq!(table(&out.join("summary.csv")).len(), 6);
}

#[test]
fn shards_together_equal_one_run_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let sets = dir.path().join("sets.csv");
    let mut text = String::from("name,src.u,src.k,dst.T\n");
    for i in 0..12 {
        text.push_str(&format!(
            "s{i:02},{},{},{}\n",
            1 + i % 3,
            0.5 + 0.25 * f64::from(i),
            0.05 + 0.01 * f64::from(i)
        ));
    }
    std::fs::write(&sets, text).unwrap();
    let run = |out: &Path, shard: Option<&str>| {
        let mut args = vec![
            "batch",
            "run",
            s(&ssp),
            "--sets",
            s(&sets),
            "--out-dir",
            s(out),
            "--step",
            "0.01",
            // Not the String output `resources`: it names the temporary unpacked folder.
            "--record",
            "src.y",
            "--record",
            "dst.y",
            "--summary",
            "dst.y:final,mae,rms",
            "--summary",
            "src.z:max",
        ];
        if let Some(shard) = shard {
            args.extend(["--shard", shard]);
        }
        let o = pgnn_in(tmp.path(), &args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let whole = dir.path().join("whole");
    run(&whole, None);
    let sharded = dir.path().join("sharded");
    let mut counted = 0;
    for shard in ["1/3", "2/3", "3/3"] {
        let stdout = run(&sharded, Some(shard));
        // "shard 2/3: K of 12 sets; merge the shards with ..."
        let runs: usize = stdout
            .lines()
            .find_map(|l| l.strip_prefix(&format!("shard {shard}: ")))
            .and_then(|l| l.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap();
        assert!(runs < 12, "{stdout}");
        counted += runs;
        assert!(
            !sharded.join("summary.csv").exists(),
            "a shard writes no summary.csv"
        );
    }
    assert_eq!(counted, 12);
    let o = pgnn_in(tmp.path(), &["batch", "gather", s(&sharded)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for i in 0..12 {
        let name = format!("s{i:02}.csv");
        let a = std::fs::read(whole.join(&name)).unwrap();
        assert!(a.len() > 1000, "{name}");
        assert!(
            a == std::fs::read(sharded.join(&name)).unwrap(),
            "{name} differs"
        );
    }
    // summary.csv equal but for its last column, the wall time.
    let without_wall_time = |p: &Path| -> Vec<String> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
            .collect()
    };
    let a = without_wall_time(&whole.join("summary.csv"));
    assert_eq!(a, without_wall_time(&sharded.join("summary.csv")));
    assert_eq!(a.len(), 13);
    assert_eq!(
        a[0],
        "name,src.u,src.k,dst.T,status,reason,dst.y:final,dst.y:mae,dst.y:rms,src.z:max"
    );
    // The heat map of the gathered table draws (one cell per set).
    let png = dir.path().join("map.png");
    let o = pgnn_in(
        tmp.path(),
        &[
            "batch",
            "plot",
            s(&sharded.join("summary.csv")),
            "--x",
            "src.u",
            "--y",
            "src.k",
            "--value",
            "dst.y:final",
            "--out",
            s(&png),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("3 x 12 cells in 1 panels"));
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // Row s04: src.u = 2, k = 1.5: src.z = k u = 3 throughout.
    assert!(
        a[5].starts_with("s04,2,1.5,0.09,ok,,") && a[5].ends_with(",3.0"),
        "{}",
        a[5]
    );
}

#[test]
fn no_traces_keeps_only_the_summaries() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let sets = dir.path().join("sets.csv");
    std::fs::write(&sets, "name,src.u\na,1\nb,2\n").unwrap();
    let out = dir.path().join("out");
    let summarize = |spec: &str| {
        pgnn_in(
            tmp.path(),
            &[
                "batch",
                "run",
                s(&ssp),
                "--sets",
                s(&sets),
                "--out-dir",
                s(&out),
                "--step",
                "0.01",
                "--no-traces",
                "--summary",
                spec,
            ],
        )
    };
    let o = summarize("src.y:final");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(names(&out), ["summaries", "summary.csv"]);
    let rows = table(&out.join("summary.csv"));
    // y(1) = u (1 - exp(-1 / 0.1)).
    let exact = 2.0 * (1.0 - (-10.0f64).exp());
    assert!((rows[1]["src.y:final"].parse::<f64>().unwrap() - exact).abs() < 1e-12);
    // A summary of a variable the system does not have fails the set, with the name.
    let o = summarize("src.nope:final");
    assert_eq!(o.status.code(), Some(1));
    let rows = table(&out.join("summary.csv"));
    assert_eq!(rows[0]["status"], "failed");
    assert!(rows[0]["reason"].contains("nope"), "{:?}", rows[0]);
}

#[test]
fn each_batch_subcommand_has_its_help() {
    for sub in ["run", "slurm", "gather", "plot"] {
        let o = common::pgnn(&["batch", sub, "--help"]);
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "{sub}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            stdout.contains(&format!("Usage: pgnn batch {sub} ")),
            "{sub}: {stdout}"
        );
    }
    let o = common::pgnn(&["batch", "--help"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    for sub in ["run", "slurm", "gather", "plot"] {
        assert!(stdout.contains(&format!("  {sub} ")), "{stdout}");
    }
    // The processes the batch starts are not for the user.
    assert!(
        !stdout.contains("  task ") && !stdout.contains("  one-set "),
        "{stdout}"
    );
}

/// What a Slurm array task runs, without Slurm: the dry run's script holds the batch as
/// JSON, and `pgnn batch task` given it on stdin runs its shard as `batch run --shard`
/// would.
#[test]
fn the_slurm_script_carries_the_batch_to_its_tasks() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let sets = dir.path().join("sets.csv");
    std::fs::write(&sets, "name,src.u\na,1\nb,2\nc,3\n").unwrap();
    let out = dir.path().join("out");
    let o = pgnn_in(
        tmp.path(),
        &[
            "batch",
            "slurm",
            s(&ssp),
            "--sets",
            s(&sets),
            "--out-dir",
            s(&out),
            "--step",
            "0.01",
            "--no-traces",
            "--summary",
            "src.y:final",
            "--partition",
            "debug",
            "--sets-per-task",
            "2",
            "--dry-run",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(!out.exists(), "a dry run writes nothing");
    assert!(script.contains("#SBATCH --array=1-2\n"), "{script}");
    let (head, rest) = script
        .split_once("<<'END_OF_BATCH'\n")
        .unwrap_or_else(|| panic!("{script}"));
    assert!(
        head.ends_with("batch task --shard \"${SLURM_ARRAY_TASK_ID}/2\" --resume "),
        "{head}"
    );
    let (json, tail) = rest.split_once('\n').unwrap();
    assert_eq!(tail, "END_OF_BATCH\n");
    assert!(!json.contains("partition"), "{json}");
    for shard in ["1/2", "2/2"] {
        let mut task = std::process::Command::new(env!("CARGO_BIN_EXE_pgnn"))
            .env("TMPDIR", tmp.path())
            .args(["batch", "task", "--shard", shard, "--resume"])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        use std::io::Write;
        task.stdin
            .take()
            .unwrap()
            .write_all(json.as_bytes())
            .unwrap();
        let o = task.wait_with_output().unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(stdout.contains(&format!("shard {shard}: ")), "{stdout}");
    }
    let o = pgnn_in(tmp.path(), &["batch", "gather", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = table(&out.join("summary.csv"));
    assert_eq!(rows.len(), 3);
    assert!(rows.iter().all(|r| r["status"] == "ok"), "{rows:?}");
    // --no-traces and --summary reached the tasks.
    assert_eq!(names(&out), ["summaries", "summary.csv"]);
    let exact = 3.0 * (1.0 - (-10.0f64).exp());
    assert!((rows[2]["src.y:final"].parse::<f64>().unwrap() - exact).abs() < 1e-12);

    // A task given no description says so.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .args(["batch", "task", "--shard", "1/1"])
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("the batch description on stdin (JSON)"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
