"""Benchmark runner (not a test): runs the benchmarks and prints, from this one
run, every figure of its table beside its anchor as a ratio with "met" or "missed".

    bash scripts/bench.sh [--reproduce] [--cycles 10] [--repeats 5]
    (= .venv/bin/python tests/bench_table.py ...)

Each benchmark prints its figures as lines `TABLE | figure | now | target | met|missed`;
this runner runs them one after the other (never two at once: they would time each
other), collects those lines and prints them as one Markdown table:

- `tests/bench_masters.py`: the in-process loop (`cargo bench -p pgnn-physics --bench
  closed_loop`), our master, the fmpy loop and ecos on ClmLoop.ssp;
- `cargo bench -p fmu-controller --bench sample_latency`: the controller FMU's sample
  through the C API;
- `cargo bench -p pgnn-training --bench training`: the trainlm epoch and 50 restarts;
- with `--reproduce` (minutes): `pgnn reproduce --quick` and `pgnn reproduce --restarts 50`
  timed as whole processes (the latter against the < 120 s target).

Needs `cargo xtask fmu` and `cargo build --release -p pgnn-master` first. The machine's
load average is printed before and after: on a shared machine the figures follow it.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PGNN = ROOT / "target" / "release" / "pgnn"
REPRODUCE_TARGET_S = 120.0


def table_lines(text):
    """The `TABLE | ...` lines of a benchmark's output, split into their four fields."""
    rows = []
    for line in text.splitlines():
        if line.startswith("TABLE |"):
            fields = [f.strip() for f in line.split("|")[1:]]
            if len(fields) == 4:
                rows.append(fields)
    return rows


def run(label, cmd):
    """Runs one benchmark, echoing its output; its TABLE rows (none if it failed)."""
    print(f"\n==> {label}: {' '.join(map(str, cmd))}", flush=True)
    t = time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    print(p.stdout, end="")
    if p.returncode != 0:
        print(p.stderr, end="")
        print(f"(failed with exit code {p.returncode} after {time.perf_counter() - t:.0f} s)")
        return [[label, f"failed (exit code {p.returncode})", "", "missed"]]
    rows = table_lines(p.stdout)
    if not rows:
        rows = [[label, "printed no TABLE line", "", "missed"]]
    return rows


def timed(label, cmd, target_s=None):
    """One whole process, timed: a TABLE row with its wall time."""
    print(f"\n==> {label}: {' '.join(map(str, cmd))}", flush=True)
    t = time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    s = time.perf_counter() - t
    if p.returncode != 0:
        print(p.stderr[-2000:])
        return [label, f"failed after {s:.0f} s", "", "missed"]
    print(f"{s:.1f} s")
    if target_s is None:
        return [label, f"{s:.1f} s", "(no target)", "-"]
    return [label, f"{s:.1f} s", f"< {target_s:g} s", "met" if s < target_s else "missed"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reproduce", action="store_true", help="also time pgnn reproduce --quick and --restarts 50 (minutes)")
    ap.add_argument("--cycles", type=int, default=10, help="bench_masters.py --cycles")
    ap.add_argument("--repeats", type=int, default=5, help="bench_masters.py --repeats")
    a = ap.parse_args()
    load = os.getloadavg()
    start = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
    print(f"{start}, {os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")

    rows = []
    py = sys.executable
    rows += run("masters", [py, "tests/bench_masters.py", "--cycles", str(a.cycles), "--repeats", str(a.repeats)])
    rows += run("controller sample latency", ["cargo", "bench", "-p", "fmu-controller", "--bench", "sample_latency"])
    rows += run("training", ["cargo", "bench", "-p", "pgnn-training", "--bench", "training"])
    if a.reproduce:
        out = Path(tempfile.mkdtemp(prefix="bench-reproduce-"))
        rows.append(timed("pgnn reproduce --quick, whole process", [PGNN, "reproduce", "--quick", "--out", out / "quick"]))
        rows.append(timed("pgnn reproduce --restarts 50 through the FMUs, whole process", [PGNN, "reproduce", "--restarts", "50", "--out", out / "full"], REPRODUCE_TARGET_S))

    load = os.getloadavg()
    print(f"\nload average at the end {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}\n")
    print("| figure | now | target | |")
    print("|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    missed = sum(r[3] == "missed" for r in rows)
    print(f"\n{len(rows) - missed} of {len(rows)} rows met or without target, {missed} missed")


if __name__ == "__main__":
    main()
