"""`pgnn simulate --isolate` on the project's own loop (target/fmu/ClmLoop.ssp: the plant and
controller FMUs, one nominal motion): each FMU in a child process gives the in-process
results byte for byte, with both algorithms. The crash cases are in
master/tests/isolate_cli.rs (the C FMU of tests/plants/crasher)."""

import subprocess

import pytest

from conftest import ROOT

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
