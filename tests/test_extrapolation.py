"""The x rows (docs/extrapolation.md) through the FMUs: the envelope identification runs the
controller FMU on a reference the master feeds to its `r_next` input, and gives the in-process
run's data and every row's tracking MAE bit for bit; the x models ship in their controller FMUs
and record their compliance."""

import json
import subprocess
import zipfile

import pytest


@pytest.fixture(scope="module")
def x_runs(pgnn, fmus, tmp_path_factory):
    plant, _ = fmus
    base = tmp_path_factory.mktemp("extrapolation")
    cosim, in_process = base / "fmus", base / "in-process"
    # gamma_ZE fixed at 0.1 (one training per configuration; `auto`, the default, trains three).
    common = ["reproduce", "--restarts", "1", "--extrapolation", "--compliance-envelope", "0.1"]
    subprocess.run([str(pgnn), *common, "--out", str(cosim), "--fmu-dir", str(plant.parent)], check=True)
    subprocess.run([str(pgnn), *common, "--in-process", "--out", str(in_process)], check=True)
    return cosim, in_process


def test_the_envelope_identification_through_the_fmus_is_the_in_process_one(x_runs):
    cosim, in_process = x_runs
    a = (cosim / "identification-x.csv").read_bytes()
    assert a == (in_process / "identification-x.csv").read_bytes()
    # Two rounds of four motions: 0.25, 0.125, 0.0625 and 0.03125 m/s, none the paper's.
    assert a.count(b"\n") > (cosim / "identification.csv").read_bytes().count(b"\n")
    ra = json.loads((cosim / "results.json").read_text())
    rb = json.loads((in_process / "results.json").read_text())
    x_rows = [n for n in ra["mae_um"] if n.endswith("-x") or n[5:6] == "x"]
    assert sorted(x_rows) == sorted(
        ["mass-x", "friction-x"]
        + [f"pgnn{k}x-n{n}-{a}" for k in (1, 2) for n in (2, 4) for a in ("relu", "tanh")]
    )
    assert ra["mae_um"] == rb["mae_um"]
    assert ra["mse_n2"] == rb["mse_n2"]


def test_the_x_models_ship_in_their_fmus_and_record_their_compliance(x_runs):
    cosim, _ = x_runs
    model = json.loads((cosim / "models" / "pgnn2x-n2-tanh.json").read_text())
    c = model["training"]["compliance"]
    assert (c["gamma_envelope"], c["envelope_velocity"], c["envelope_acceleration"]) == (0.1, 0.25, 20.0)
    assert c["envelope_position"] == [0.0, 0.05]
    with zipfile.ZipFile(cosim / "fmus" / "PgnnController-pgnn2x-n2-tanh.fmu") as z:
        shipped = json.loads(z.read("resources/feedforward.json"))
    assert shipped["training"]["compliance"] == c
    report = (cosim / "report.md").read_text()
    assert "### Off the training motion: the x rows" in report
