"""Master conformance against fmpy on a foreign FMU that ends the simulation itself
(tests/plants/counter/counter.c: a step that would pass stop_at returns fmi2Discard and
fmi2GetBooleanStatus(fmi2Terminated) says true), and `pgnn simulate` on a single `.fmu`
with an input CSV in fmpy's format.

fmpy (`simulate_fmu`, FMI 2.0 co-simulation) records every communication point up to the
refused step and then, on Discard + Terminated, one more row at fmi2LastSuccessfulTime: the
counter stays at the start of the refused step, so fmpy's last row repeats the one before.
Our master ends at that last completed point without the repetition; the rows up to there
are the same."""

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.util import read_csv as fmpy_read_csv

from cosim_tools import compile_c_fmu, read_csv

COUNTER_DIR = Path(__file__).resolve().parent / "plants" / "counter"
STEP = 0.01
STOP_AT = 0.37  # not on the grid: the step from 0.37 would pass it
OUTPUTS = ["area", "count", "odd"]


@pytest.fixture(scope="module")
def counter_fmu(tmp_path_factory):
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` (scripts/setup.sh installs gcc)")
    return compile_c_fmu(COUNTER_DIR / "counter.c", COUNTER_DIR / "modelDescription.xml", tmp_path_factory.mktemp("counter"), "CounterC")


def run_pgnn(pgnn, fmu, out, *args):
    cmd = [str(pgnn), "simulate", str(fmu), "--out", str(out), "--step", str(STEP), "--stop-time", "1", *map(str, args)]
    return subprocess.run(cmd, capture_output=True, text=True)


def fmpy_rows(fmu, **kwargs):
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=STEP, output=OUTPUTS, **kwargs)
    return np.column_stack([res["time"]] + [res[n].astype(float) for n in OUTPUTS])


def our_rows(csv):
    data = read_csv(csv)
    assert list(data) == ["time", *OUTPUTS]
    return np.column_stack([data[n] for n in ["time", *OUTPUTS]])


def test_an_fmu_that_terminates_ends_the_run_cleanly_with_fmpys_rows(pgnn, counter_fmu, tmp_path):
    run = run_pgnn(pgnn, counter_fmu, tmp_path / "ours.csv", "--set", f"stop_at={STOP_AT}")
    assert run.returncode == 0, run.stderr
    assert "FMU 'CounterC' terminated the simulation at t = 0.37" in run.stderr
    ours = our_rows(tmp_path / "ours.csv")
    # Every point from 0 to 0.37, the default recording with the Integer and Boolean outputs.
    assert len(ours) == 38
    assert ours[-1, 0] == pytest.approx(0.37, abs=1e-12)
    assert list(ours[:, 2]) == list(range(38))
    assert list(ours[:, 3]) == [n % 2 for n in range(38)]
    ref = fmpy_rows(counter_fmu, start_values={"stop_at": STOP_AT})
    assert len(ref) == 39
    assert np.array_equal(ref[-1], ref[-2])  # fmpy's row at fmi2LastSuccessfulTime
    assert np.array_equal(ours, ref[:-1])


def test_a_discard_without_terminated_is_an_error_naming_the_fmu_and_time(pgnn, counter_fmu, tmp_path):
    run = run_pgnn(pgnn, counter_fmu, tmp_path / "ours.csv", "--set", f"stop_at={STOP_AT}", "--set", "terminate_at_stop=false")
    assert run.returncode != 0
    assert "t = 0.37" in run.stderr and "CounterC" in run.stderr, run.stderr
    # The rows before the failure are kept, beside the untouched --out.
    assert not (tmp_path / "ours.csv").exists()
    assert len(our_rows(tmp_path / "ours.csv.partial")) == 38


INPUT_CSV = """time,u,increment,enable
0,0,1,1
0.1,2,1,1
0.2,2,3,0
0.2,-1,3,1
0.3,4,2,1
0.5,4,5,0
"""


def test_a_single_fmu_with_an_input_csv_gives_fmpys_rows(pgnn, counter_fmu, tmp_path):
    csv = tmp_path / "input.csv"
    csv.write_text(INPUT_CSV)
    run = run_pgnn(pgnn, counter_fmu, tmp_path / "ours.csv", "--input", csv, "--set", "stop_at=0.6")
    assert run.returncode == 0, run.stderr
    ours = our_rows(tmp_path / "ours.csv")
    signals = fmpy_read_csv(str(csv))
    ref = fmpy_rows(counter_fmu, start_values={"stop_at": 0.6}, input=signals)
    assert np.array_equal(ours, ref[:-1])
    assert len(ours) == 61
    # u ramps 0 -> 2 over [0, 0.1] (interpolated: area = sum of 20 t_n h), then is held
    # flat; increment and enable are held, the second row at t = 0.2 winning at 0.2.
    assert ours[10, 1] == pytest.approx(0.09, rel=1e-12)
    assert [ours[n, 2] for n in (20, 30, 50, 60)] == [20, 50, 90, 90]
