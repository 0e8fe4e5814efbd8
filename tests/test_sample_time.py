"""Any sample time, end to end, on Motor8 (tests/plants/motor8): `pgnn identify --plant
--ts T` -> `pgnn train` -> `pgnn export` -> `pgnn evaluate` at 4 kHz (2.5e-4 s), 8 kHz
(1.25e-4 s, not a whole number of 1e-4 s samples) and 20 kHz (5e-5 s); the exported 8 kHz
controller passes `fmpy validate`, runs in fmpy at its own step and gives there what
`pgnn evaluate` measured; the least-squares baselines as model files (`pgnn train --kind
friction`), which PGNN-II beats on the nominal reference; and the closed-loop selection
on data at 8 kHz."""

import json
import re
import shutil
import subprocess
import zipfile

import numpy as np
import pytest

from cosim_tools import build_motor8, fmpy_plant_loop, read_csv

FEEDBACK = ["--mass", "8", "--fb-bandwidth", "20"]
NOMINAL_DURATION = 3.934  # s: one nominal back-and-forth motion
RATES = {"4kHz": 2.5e-4, "8kHz": 1.25e-4, "20kHz": 5e-5}


def run(pgnn, *args):
    cmd = [str(pgnn), *map(str, args)]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, f"{' '.join(cmd)}:\n{out.stdout}{out.stderr}"
    return out.stdout


@pytest.fixture(scope="module")
def motor8(tmp_path_factory):
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` (scripts/setup.sh installs gcc)")
    return build_motor8(tmp_path_factory.mktemp("motor8"))


def chain(pgnn, motor8, d, ts, kind="pgnn2", cycles=1, restarts=2, data=None):
    """identify (unless `data` is given) -> train -> export -> evaluate on the nominal
    reference; returns the paths and the evaluation."""
    data = data or d / "ident.csv"
    if not data.exists():
        run(pgnn, "identify", "--plant", motor8, *FEEDBACK, "--ts", ts, "--cycles", cycles, "--out", data)
    model, fmu, ev = d / f"{kind}.json", d / f"{kind}.fmu", d / f"{kind}-eval.json"
    train = ["--restarts", restarts] if kind.startswith("pgnn") else []
    run(pgnn, "train", "--kind", kind, *train, "--data", data, "--out", model)
    run(pgnn, "export", "--model", model, *FEEDBACK, "--out", fmu)
    run(pgnn, "evaluate", "--plant", motor8, "--controller", fmu, "--trajectory", "nominal", "--json", ev)
    return {"data": data, "model": model, "fmu": fmu, "eval": json.loads(ev.read_text())}


@pytest.mark.parametrize("rate", list(RATES))
def test_the_chain_runs_at_the_sample_time_of_the_data(pgnn, fmus, motor8, tmp_path, rate):
    ts = RATES[rate]
    c = chain(pgnn, motor8, tmp_path, ts)
    # The data are on the grid k*ts (from the sample index, not a running sum) ...
    t = read_csv(c["data"])["time"]
    assert np.array_equal(t, np.arange(len(t)) * ts)
    # ... the model records ts, and the export samples at it (start value and step).
    assert json.loads(c["model"].read_text())["network"]["ts"] == ts
    with zipfile.ZipFile(c["fmu"]) as z:
        assert json.loads(z.read("resources/defaults.json"))["ts"] == ts
        md = z.read("modelDescription.xml").decode()
    assert float(re.search(r'stepSize="([^"]+)"', md).group(1)) == ts
    # The evaluation ran one nominal motion on the controller's grid, and tracked.
    ev = c["eval"]
    assert ev["samples"]["nominal"] == round(NOMINAL_DURATION / ts)
    assert 0.5 < ev["mae_um"]["nominal"] < 10.0, ev


def test_an_8_khz_controller_validates_and_runs_in_fmpy_at_its_step(pgnn, fmus, motor8, tmp_path, fmpy_command):
    ts = RATES["8kHz"]
    c = chain(pgnn, motor8, tmp_path, ts)
    out = subprocess.run([fmpy_command, "validate", str(c["fmu"])], capture_output=True, text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr
    from fmpy import read_model_description, simulate_fmu

    md = read_model_description(str(c["fmu"]))
    assert float(md.defaultExperiment.stepSize) == ts
    # The controller alone at its own step: one output row per sample.
    res = simulate_fmu(str(c["fmu"]), step_size=ts, output_interval=ts, stop_time=0.05, output=["r", "u"])
    assert len(res) == round(0.05 / ts) + 1
    assert np.all(np.isfinite(res["u"]))
    # `pgnn simulate` without --step runs it at the step its DefaultExperiment declares, and
    # gives fmpy's reference r on that grid.
    csv = tmp_path / "alone.csv"
    run(pgnn, "simulate", c["fmu"], "--stop-time", "0.05", "--record", "r", "--out", csv)
    ours = np.genfromtxt(csv, delimiter=",", names=True)
    assert len(ours) == len(res)
    assert np.allclose(np.diff(ours["time"]), ts, rtol=0, atol=1e-12)
    assert np.array_equal(ours["r"], res["r"])
    # In closed loop with Motor8 on our master's grid of 1.25e-4 s steps: the MAE and the
    # largest error `pgnn evaluate` measured, bit for bit.
    ev = c["eval"]
    steps = ev["samples"]["nominal"]
    loop = fmpy_plant_loop(motor8, c["fmu"], steps, plant_input="F", plant_output="x", h=ts,
                           controller_start={"feedforward": "default", "trajectory": "nominal", "cycles": 1},
                           on_master_grid=True)
    total = 0.0
    for x in np.abs(loop["e"]):
        total += float(x)
    assert total / steps * 1e6 == ev["mae_um"]["nominal"]
    assert float(np.max(np.abs(loop["e"]))) * 1e6 == ev["max_error_um"]["nominal"]


def test_pgnn2_beats_the_friction_compensator_at_8_khz(pgnn, fmus, motor8, tmp_path):
    ts = RATES["8kHz"]
    pgnn2 = chain(pgnn, motor8, tmp_path, ts, cycles=4, restarts=5)
    friction = chain(pgnn, motor8, tmp_path, ts, kind="friction", data=pgnn2["data"])
    model = json.loads(friction["model"].read_text())
    assert model["kind"] == "friction" and model["ts"] == ts
    assert 7.9 < model["m"] < 8.1, model
    mae = {k: c["eval"]["mae_um"]["nominal"] for k, c in (("pgnn2", pgnn2), ("friction", friction))}
    print(f"\n8 kHz nominal MAE: PGNN-II {mae['pgnn2']:.3f} um, friction compensator {mae['friction']:.3f} um")
    assert mae["pgnn2"] < mae["friction"], mae


def test_the_mass_baseline_is_a_model_file_and_network_options_are_refused(pgnn, fmus, motor8, tmp_path):
    data = tmp_path / "ident.csv"
    run(pgnn, "identify", "--plant", motor8, *FEEDBACK, "--ts", RATES["8kHz"], "--cycles", 1, "--out", data)
    run(pgnn, "train", "--kind", "mass", "--data", data, "--out", tmp_path / "mass.json")
    model = json.loads((tmp_path / "mass.json").read_text())
    assert model["kind"] == "mass" and model["ts"] == RATES["8kHz"] and 7.5 < model["m"] < 8.5, model
    out = subprocess.run([str(pgnn), "train", "--kind", "friction", "--data", str(data), "--out", str(tmp_path / "f.json"),
                          "--plant", str(motor8)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 1, out.stdout + out.stderr
    assert "--plant applies to the networks' training, not to the least-squares baseline --kind friction" in out.stderr
    assert not (tmp_path / "f.json").exists()


def test_the_closed_loop_selection_runs_at_the_data_s_sample_time(pgnn, fmus, motor8, tmp_path):
    data = tmp_path / "ident.csv"
    run(pgnn, "identify", "--plant", motor8, *FEEDBACK, "--ts", RATES["8kHz"], "--cycles", 1, "--out", data)
    out = run(pgnn, "train", "--kind", "pgnn2", "--restarts", 2, "--data", data, "--out", tmp_path / "m.json",
              "--plant", motor8, *FEEDBACK)
    assert re.search(r"closed-loop selection on the nominal reference of .*: [12] candidates run, 0 diverged", out), out
