"""`pgnn simulate --isolate` on the project's own loop (target/fmu/ClmLoop.ssp: the plant and
controller FMUs, one nominal motion): each FMU in a child process gives the in-process
results byte for byte, with both algorithms. The crash cases are in
master/tests/isolate_cli.rs (the C FMU of tests/plants/crasher)."""

import os
import subprocess

import pytest

from conftest import ROOT
from cosim_tools import build_crasher_fmu

STOP = "3.934"


@pytest.fixture(scope="module")
def ssp(fmus):
    path = fmus[0].parent / "ClmLoop.ssp"
    if not path.exists():
        subprocess.run(["cargo", "xtask", "fmu"], cwd=ROOT, check=True)
    return path


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_isolated_clm_loop_equals_in_process_byte_for_byte(pgnn, ssp, tmp_path, algorithm):
    csvs = []
    for isolate in (False, True):
        out = tmp_path / f"{algorithm}-{isolate}.csv"
        args = [str(pgnn), "simulate", str(ssp), "--stop-time", STOP, "--algorithm", algorithm, "--quiet", "--out", str(out)]
        if isolate:
            args.append("--isolate")
        run = subprocess.run(args, capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        csvs.append(out.read_bytes())
    lines = csvs[0].decode().splitlines()
    assert len(lines) == 1 + 39341
    assert "plant.y" in lines[0] and "controller.u" in lines[0]
    # The mover moves: the comparison is not one of zeros.
    assert max(abs(float(row.split(",")[1 + lines[0].split(",")[1:].index("plant.y")])) for row in lines[1:]) > 1e-3
    assert csvs[0] == csvs[1]


@pytest.mark.parametrize(
    "mode, ended",
    [(1, "killed by signal 11 (SIGSEGV)"), (2, "killed by signal 6 (SIGABRT"), (3, "exited with status 3")],
)
def test_a_crashing_single_fmu_is_reported_and_its_rows_kept(pgnn, tmp_path, mode, ended):
    fmu = build_crasher_fmu(tmp_path)
    out = tmp_path / "run.csv"
    (tmp_path / "tmp").mkdir()
    args = [str(pgnn), "simulate", str(fmu), "--isolate", "--step", "0.01", "--quiet", "--out", str(out)]
    args += ["--set", f"crash_mode={mode}", "--set", "crash_at=0.505", "--set", "u=2"]
    run = subprocess.run(args, capture_output=True, text=True, env={**os.environ, "TMPDIR": str(tmp_path / "tmp")})
    assert run.returncode == 4, run.stderr
    assert f"FMU `Crasher` (Crasher.fmu) crashed at t = 0.5 s in fmi2DoStep: {ended}" in run.stderr
    rows = (tmp_path / "run.csv.partial").read_text().splitlines()
    assert rows[0] == "time,y,steps"
    # Every completed step, t = 0 ..= 0.5: y = 2 t, steps counted.
    assert len(rows) == 1 + 51
    for n, row in enumerate(rows[1:]):
        t, y, steps = (float(x) for x in row.split(","))
        assert abs(t - 0.01 * n) < 1e-12 and abs(y - 2 * t) < 1e-12 and steps == n
    assert not out.exists()
    assert list((tmp_path / "tmp").iterdir()) == []
