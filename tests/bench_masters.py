"""Benchmark (not a test): steps per second of our master on ClmLoop.ssp against the
in-process closed loop, the fmpy FMU2Slave loop and ecos, all in this one run, printed as
ratios with the issue's targets marked met or missed.

    .venv/bin/python tests/bench_masters.py [--cycles 10] [--repeats 3] [--cargo-bench]

Every run is `--cycles` nominal back-and-forth motions (controller.cycles, through an SSP
parameter binding, so ecos and our master run the same file), Ts = 1e-4 s. Process
start-up (unpacking the SSP, loading the FMUs) is measured by a ten-step run (ecos crashes, SIGFPE, on runs under ten steps) and reported
separately; steady steps/s = steps / (wall - start-up). Best of --repeats. Our master and
ecos are timed twice: recording plant.y and controller.u to CSV at every step, and
without recording (our --decimation N, ecos --noCsv). The in-process loop is `pgnn loop`
(CSV of 7 columns at every step) and, with --cargo-bench, `cargo bench -p pgnn-physics
--bench closed_loop` (no recording; honours CARGO_TARGET_DIR).
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from conftest import CONTROLLER_FMU, PGNN, PLANT_FMU, ROOT, resource  # noqa: E402
from cosim_tools import NOMINAL_CYCLE, ecos_executable, with_controller_binding  # noqa: E402
from fmi_loop import closed_loop  # noqa: E402

H = 1e-4


def wall(cmd, **kw):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)
    return time.perf_counter() - t


def best(f, repeats):
    return min(f() for _ in range(repeats))


class Row:
    def __init__(self, name, steps, seconds, startup=0.0, note=""):
        self.name, self.steps, self.seconds, self.startup, self.note = name, steps, seconds, startup, note

    @property
    def rate(self):
        return self.steps / max(self.seconds - self.startup, 1e-9)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cycles", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--cargo-bench", action="store_true", help="also run cargo bench -p pgnn-physics --bench closed_loop")
    a = ap.parse_args()

    for p in (PGNN, PLANT_FMU, CONTROLLER_FMU, PLANT_FMU.parent / "ClmLoop.ssp"):
        if not p.exists():
            sys.exit(f"missing {p.relative_to(ROOT)}: run `cargo xtask fmu` and `cargo build --release -p pgnn-master`")
    steps = a.cycles * NOMINAL_CYCLE
    stop = f"{steps * H:.4f}"
    tmp = Path(tempfile.mkdtemp(prefix="bench-masters-"))
    ssp, _ = with_controller_binding(PLANT_FMU.parent / "ClmLoop.ssp", tmp, {"cycles": a.cycles}, set_name="bench")
    rows = {}
    print(f"ClmLoop, {a.cycles} nominal cycles = {steps} steps of {H} s, best of {a.repeats}, on {os.cpu_count()} cores\n")

    # our master
    record = ["--record", "plant.y", "--record", "controller.u"]
    base = [str(PGNN), "simulate", str(ssp), "--quiet", "--out", str(tmp / "ours.csv")]
    startup = best(lambda: wall(base + ["--stop-time", "0.001"] + record), a.repeats)
    rows["ours_csv"] = Row("ours, Gauss-Seidel, CSV of 2 variables", steps, best(lambda: wall(base + ["--stop-time", stop] + record), a.repeats), startup)
    rows["ours"] = Row("ours, Gauss-Seidel, no recording", steps, best(lambda: wall(base + ["--stop-time", stop, "--decimation", str(steps)] + record), a.repeats), startup)
    rows["ours_jac"] = Row("ours, Jacobi, no recording", steps, best(lambda: wall(base + ["--stop-time", stop, "--algorithm", "jacobi", "--decimation", str(steps)] + record), a.repeats), startup)

    # in process
    model = resource(CONTROLLER_FMU, "feedforward.json", tmp)
    loop = [str(PGNN), "loop", "--feedforward", "friction", "--model-file", str(model), "--cycles", str(a.cycles), "--out", str(tmp / "loop.csv")]
    rows["loop"] = Row("in process, pgnn loop, CSV of 7 columns", steps, best(lambda: wall(loop), a.repeats))
    if a.cargo_bench:
        out = subprocess.run(["cargo", "bench", "-p", "pgnn-physics", "--bench", "closed_loop"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
        m = re.search(r"adaptive \(default\)\s+([\d.]+) M samples/s", out)
        rows["bench"] = Row("in process, cargo bench closed_loop (no recording)", steps, steps / (float(m.group(1)) * 1e6))

    # fmpy FMU2Slave loop (Python; records 7 values per step into numpy arrays)
    def fmpy_once():
        t = time.perf_counter()
        closed_loop(PLANT_FMU, CONTROLLER_FMU, steps, controller_start={"cycles": a.cycles})
        return time.perf_counter() - t

    def fmpy_startup():
        t = time.perf_counter()
        closed_loop(PLANT_FMU, CONTROLLER_FMU, 10)
        return time.perf_counter() - t

    rows["fmpy"] = Row("fmpy FMU2Slave loop (Python)", steps, fmpy_once(), best(fmpy_startup, a.repeats))

    # ecos (the command inside ecospy)
    ecos = None
    try:
        ecos = ecos_executable()
    except (ImportError, OSError) as e:
        print(f"ecos: not available ({e})")
    if ecos:
        cfg = tmp / "csv.xml"
        cfg.write_text(
            '<?xml version="1.0" encoding="UTF-8"?>\n<ecos:CsvConfig xmlns:ecos="http://github.com/Ecos-platform/ecos"><ecos:components>'
            '<ecos:component name="plant"><ecos:variable name="y"/></ecos:component>'
            '<ecos:component name="controller"><ecos:variable name="u"/></ecos:component></ecos:components></ecos:CsvConfig>\n'
        )
        ebase = [str(ecos), "simulate", "--path", str(ssp), "--parameterSet", "bench", "--stepSize", str(H), "-l", "warn"]
        for key, extra, label in (("ecos_csv", ["--csvConfig", str(cfg)], "CSV of 2 variables"), ("ecos", ["--noCsv"], "no recording")):
            for par, plabel in (([], "parallel"), (["--noParallel"], "serial")):
                cmd = ebase + extra + par
                st = best(lambda: wall(cmd + ["--stopTime", "0.001"], cwd=tmp), a.repeats)
                r = Row(f"ecos, {plabel}, {label}", steps, best(lambda: wall(cmd + ["--stopTime", stop], cwd=tmp), a.repeats), st)
                if key not in rows or r.rate > rows[key].rate:
                    rows[key] = r
                rows[key + "_" + plabel] = r

    print(f"{'':52s} {'wall [s]':>9s} {'start-up':>9s} {'steps/s':>12s}")
    for k, r in rows.items():
        if k in ("ecos", "ecos_csv"):
            continue  # printed under their parallel/serial names
        print(f"  {r.name:50s} {r.seconds:9.3f} {r.startup:9.3f} {r.rate:12.0f}")

    def target(label, ratio, goal, sense=">="):
        ok = ratio >= goal if sense == ">=" else ratio <= goal
        print(f"  {label:62s} {ratio:8.2f}x   target {sense} {goal:g}x: {'met' if ok else 'MISSED'}")

    print("\nRatios (steady steps/s)")
    ref = rows.get("bench", rows["loop"])
    target(f"FMI overhead, no recording: {'cargo bench' if ref is rows.get('bench') else 'pgnn loop'} / ours", ref.rate / rows["ours"].rate, 1.5, "<=")
    target("FMI overhead, both writing CSV: pgnn loop (7 columns) / ours (2)", rows["loop"].rate / rows["ours_csv"].rate, 1.5, "<=")
    target("ours no recording / fmpy loop", rows["ours"].rate / rows["fmpy"].rate, 50)
    target("ours CSV of 2 variables / fmpy loop (in memory)", rows["ours_csv"].rate / rows["fmpy"].rate, 50)
    if "ecos" in rows:
        target(f"ours no recording / best ecos no recording ({rows['ecos'].name.split(',')[1].strip()})", rows["ours"].rate / rows["ecos"].rate, 10)
        target(f"ours CSV / best ecos CSV ({rows['ecos_csv'].name.split(',')[1].strip()})", rows["ours_csv"].rate / rows["ecos_csv"].rate, 10)
    print(f"\nstart-up (ten-step run): ours {rows['ours'].startup * 1e3:.1f} ms" + (f", ecos {rows['ecos'].startup * 1e3:.1f} ms" if "ecos" in rows else "") + f", fmpy {rows['fmpy'].startup * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
