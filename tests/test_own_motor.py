"""Your own motor: the paper's method on a plant FMU this project did not make, Motor8 (the
8 kg C plant of tests/plants/motor8: input F, outputs x and v, Stribeck friction and
cogging), through the CLI: `pgnn identify --plant` -> `pgnn train --kind pgnn2` ->
`pgnn export` -> `pgnn evaluate`, and `pgnn study --quick`; fmpy running the exported FMU
with Motor8 gives what `pgnn evaluate` reports, bit for bit; and every bad input is a clear
message and a non-zero exit, never a hang.

The feedback is set for the 8 kg mover at 20 Hz (`--mass 8 --fb-bandwidth 20`): at the
paper's 5 Hz its gain (2632 N/m) leaves the 0.3 N cogging ~100 um of error that none of
the study's feedforwards models, and every model tracks within 0.1 um of the others."""

import hashlib
import json
import math
import re
import shutil
import struct
import subprocess
import zipfile

import numpy as np
import pytest

from cosim_tools import NOMINAL_CYCLE, build_motor8, fmpy_plant_loop, read_csv

FEEDBACK = ["--mass", "8", "--fb-bandwidth", "20"]
ENVELOPE = ["--extrapolation", "--envelope-velocity", "0.25", "--envelope-acceleration", "20"]
# gamma_ZE fixed at 0.1 in the tests: one training per x configuration (`auto` trains three).
GAMMA = ["--compliance-envelope", "0.1"]
GAIN = 8 * (2 * math.pi * 20) ** 2 / 3  # N/m
TIMEOUT = 120  # s: every refusal comes in seconds; a hang fails the test


def run(pgnn, *args, check=True, timeout=None):
    cmd = [str(pgnn), *map(str, args)]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if check:
        assert out.returncode == 0, f"{' '.join(cmd)}:\n{out.stdout}{out.stderr}"
    return out


def refused(pgnn, *args, expected):
    """`pgnn args` exits 1 within TIMEOUT with `expected` in its error message."""
    out = run(pgnn, *args, check=False, timeout=TIMEOUT)
    assert out.returncode == 1, out.stdout + out.stderr
    assert expected in out.stderr, out.stderr
    return out.stderr


@pytest.fixture(scope="module")
def plants(tmp_path_factory):
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` (scripts/setup.sh installs gcc)")
    d = tmp_path_factory.mktemp("motor8")
    return {v: build_motor8(d, v) for v in (None, "extra_input", "no_real_output")}


@pytest.fixture(scope="module")
def motor8(plants):
    return plants[None]


@pytest.fixture(scope="module")
def chain(pgnn, fmus, motor8, tmp_path_factory):
    """The four commands on Motor8 (3 restarts)."""
    d = tmp_path_factory.mktemp("chain")
    out = {"dir": d, "ident": d / "ident.csv", "model": d / "pgnn2.json", "fmu": d / "Controller.fmu", "json": d / "eval.json"}
    out["identify"] = run(pgnn, "identify", "--plant", motor8, *FEEDBACK, "--out", out["ident"]).stdout
    out["train"] = run(pgnn, "train", "--kind", "pgnn2", "--restarts", 3, "--data", out["ident"], "--out", out["model"]).stdout
    out["export"] = run(pgnn, "export", "--model", out["model"], *FEEDBACK, "--out", out["fmu"]).stdout
    out["evaluate"] = run(pgnn, "evaluate", "--plant", motor8, "--controller", out["fmu"], "--json", out["json"]).stdout
    out["eval"] = json.loads(out["json"].read_text())
    return out


@pytest.fixture(scope="module")
def study(pgnn, fmus, motor8, tmp_path_factory):
    """`pgnn study --quick --extrapolation` on Motor8 (its envelope declared as 0.25 m/s and
    20 m/s^2, gamma_ZE 0.1), once for every test that needs it."""
    d = tmp_path_factory.mktemp("study")
    stdout = run(pgnn, "study", "--plant", motor8, *FEEDBACK, "--quick", *ENVELOPE, *GAMMA, "--out", d).stdout
    return d, stdout, json.loads((d / "results.json").read_text())


def data_hash(u, y, ts):
    """The training record's data hash: SHA-256 of the bits of u, then y, then ts."""
    h = hashlib.sha256()
    for x in [*u, *y, ts]:
        h.update(struct.pack("<d", x))
    return h.hexdigest()


# ----------------------------------------------------------------------------- the four commands


def test_identify_co_simulates_the_plant_and_writes_time_u_y_r(chain):
    data = read_csv(chain["ident"])
    assert list(data) == ["time", "u", "y", "r"]
    assert len(data["time"]) == 4 * NOMINAL_CYCLE
    assert np.all(np.abs(np.diff(data["time"]) - 1e-4) < 1e-12)
    assert abs(np.max(data["r"]) - 0.05) < 1e-12 and np.min(data["r"]) >= 0  # four nominal motions
    e = data["r"] - data["y"]
    assert np.max(np.abs(e)) < 5e-3  # the 20 Hz loop follows it
    assert 60 < np.std(data["u"]) < 120  # the 80 N dither dominates the force
    assert "force input F, position output x" in chain["identify"]
    assert f"feedback {GAIN!r} N/m at 20 Hz" in chain["identify"]


def test_the_model_records_the_sample_time_and_the_hash_of_its_data(chain):
    model = json.loads(chain["model"].read_text())
    data = read_csv(chain["ident"])
    assert model["kind"] == "pgnn2" and model["network"]["ts"] == 1e-4
    assert model["training"]["data_hash"] == data_hash(data["u"], data["y"], 1e-4)


def test_export_ships_the_model_and_the_feedback_and_names_them(chain, fmpy_command):
    with zipfile.ZipFile(chain["fmu"]) as z:
        md = z.read("modelDescription.xml").decode()
        page = z.read("documentation/index.html").decode()
        assert z.read("resources/feedforward.json") == chain["model"].read_bytes()
        defaults = json.loads(z.read("resources/defaults.json"))
    assert defaults == {"fb_gain": GAIN, "fb_bandwidth": 20.0, "ts": 1e-4}
    h = json.loads(chain["model"].read_text())["training"]["data_hash"]
    named = f"PGNN-II (kind pgnn2), 2 hidden neurons, tanh activation, trained on data with SHA-256 {h}"
    assert named in md and named in page
    from fmpy import read_model_description

    desc = read_model_description(str(chain["fmu"]))
    starts = {v.name: v.start for v in desc.modelVariables}
    assert float(starts["fb_gain"]) == GAIN and float(starts["fb_bandwidth"]) == 20.0
    out = subprocess.run([fmpy_command, "validate", str(chain["fmu"])], capture_output=True, text=True)
    assert "No problems found." in out.stdout, out.stdout + out.stderr


def test_exports_of_other_content_have_other_guids(pgnn, chain, fmus):
    from fmpy import read_model_description

    guid = lambda fmu: read_model_description(str(fmu)).guid  # noqa: E731
    d = chain["dir"]
    again, other = d / "again.fmu", d / "other.fmu"
    run(pgnn, "export", "--model", chain["model"], *FEEDBACK, "--out", again)
    run(pgnn, "export", "--model", chain["model"], "--mass", "8", "--out", other)
    assert guid(again) == guid(chain["fmu"])  # same content, same GUID
    assert len({guid(chain["fmu"]), guid(other), guid(fmus[1])}) == 3


def test_evaluate_prints_and_writes_mae_and_largest_error_per_reference(chain):
    ev = chain["eval"]
    assert set(ev["mae_um"]) == set(ev["max_error_um"]) == {"nominal", "fast", "slow"}
    assert (ev["input"], ev["output"], ev["fb_gain"]) == ("F", "x", GAIN)
    for ref in ("nominal", "fast", "slow"):
        assert 0 < ev["mae_um"][ref] < ev["max_error_um"][ref]
        assert f"| {ref} | {ev['mae_um'][ref]:.3f} | {ev['max_error_um'][ref]:.3f} |" in chain["evaluate"]


def test_the_exported_fmu_in_an_fmpy_loop_with_motor8_tracks_as_pgnn_evaluate_says_bit_for_bit(chain, motor8):
    """fmpy steps the FMUs on our master's grid (t_n = n h, steps t_(n+1) - t_n): Motor8
    splits each step into substeps, so it sees the last bits of the step size."""
    ev = chain["eval"]
    for ref in ("nominal", "fast", "slow"):
        steps = ev["samples"][ref]
        out = fmpy_plant_loop(
            motor8,
            chain["fmu"],
            steps,
            plant_input="F",
            plant_output="x",
            controller_start={"feedforward": "default", "trajectory": ref, "cycles": 1},
            on_master_grid=True,
        )
        # The MAE as pgnn computes it: |e| summed in order, divided by the samples.
        total = 0.0
        for x in np.abs(out["e"]):
            total += float(x)
        assert total / steps * 1e6 == ev["mae_um"][ref], ref
        assert float(np.max(np.abs(out["e"]))) * 1e6 == ev["max_error_um"][ref], ref
    assert ev["samples"]["nominal"] == NOMINAL_CYCLE
    # With exactly h per step, only those last bits differ.
    plain = fmpy_plant_loop(motor8, chain["fmu"], NOMINAL_CYCLE, plant_input="F", plant_output="x",
                            controller_start={"feedforward": "default", "trajectory": "nominal", "cycles": 1})
    assert abs(np.mean(np.abs(plain["e"])) * 1e6 / ev["mae_um"]["nominal"] - 1) < 1e-9


def test_train_with_the_plant_selects_the_restart_that_tracks_best_as_evaluate_measures_it(pgnn, chain, motor8, tmp_path):
    """`pgnn train --plant`: the same training as the chain's, each candidate
    run in closed loop with Motor8 on the nominal reference; the lowest MAE is written,
    and the MAEs it printed are what `pgnn evaluate` measures of the exported models."""
    model, fmu, ev = tmp_path / "cl.json", tmp_path / "cl.fmu", tmp_path / "cl-eval.json"
    out = run(pgnn, "train", "--kind", "pgnn2", "--restarts", 3, "--data", chain["ident"], "--out", model,
              "--plant", motor8, *FEEDBACK, "--verbose").stdout
    assert "closed-loop selection on the nominal reference of" in out and "Motor8.fmu: 3 candidates run, 0 diverged" in out, out
    mae = {int(m[1]): float(m[2]) for m in re.finditer(r"restart +(\d+): ([0-9.]+) um", out)}
    assert sorted(mae) == [0, 1, 2], out
    chosen = min(mae, key=mae.get)
    assert f"closed-loop rule: restart {chosen}, MAE {mae[chosen]:.3f} um" in out, out
    assert json.loads(model.read_text())["training"]["restart"] == chosen
    # The validation rule's restart is the chain's model (same data, seed and restarts) ...
    validation = json.loads(chain["model"].read_text())["training"]["restart"]
    assert f"validation rule:  restart {validation}, MAE {mae[validation]:.3f} um" in out, out
    # ... whose closed-loop MAE is the one `pgnn evaluate` measured of its export.
    assert f"{chain['eval']['mae_um']['nominal']:.3f}" == f"{mae[validation]:.3f}"
    run(pgnn, "export", "--model", model, *FEEDBACK, "--out", fmu)
    run(pgnn, "evaluate", "--plant", motor8, "--controller", fmu, "--trajectory", "nominal", "--json", ev)
    assert f"{json.loads(ev.read_text())['mae_um']['nominal']:.3f}" == f"{mae[chosen]:.3f}"
    assert mae[chosen] <= mae[validation]


def test_train_refuses_plant_options_without_a_plant(pgnn, fmus, motor8, tmp_path):
    refused(pgnn, "train", "--kind", "pgnn2", "--data", tmp_path / "none.csv", "--out", tmp_path / "m.json", *FEEDBACK,
            expected="--mass, --fb-gain and --fb-bandwidth set the feedback of the closed-loop selection: they need --plant")
    assert not (tmp_path / "m.json").exists()


# ----------------------------------------------------------------------------- the study


def test_the_study_writes_what_reproduce_writes_without_the_ideal_feedforward(study):
    d, stdout, results = study
    configs = [f"{k}-n{n}-{a}" for k in ("nnarx", "pgnn1", "pgnn2", "pgnn1x", "pgnn2x") for n in (2, 4) for a in ("relu", "tanh")]
    models = ["none", "mass", "friction", "mass-x", "friction-x", *configs]
    assert sorted(results["mae_um"]) == sorted(models)
    assert sorted(results["mse_n2"]) == sorted(models)
    for m in models:
        assert (d / "models" / f"{m}.json").exists(), m
        assert (d / "fmus" / f"PgnnController-{m}.fmu").exists(), m
    report = (d / "report.md").read_text()
    assert "on another plant" in report and "Motor8.fmu and PgnnController.fmu co-simulated" in report
    assert f"gain {GAIN!r} N/m, bandwidth 20 Hz" in report
    assert "ideal" not in results["mae_um"] and "Table III" in stdout
    for fig in ("feedforward_nominal.png", "tracking_errors_nominal.png"):
        assert (d / fig).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", fig


def test_the_studys_identification_is_pgnn_identify_with_the_same_settings(study, chain):
    d, _, _ = study
    mine, its = read_csv(chain["ident"]), read_csv(d / "identification.csv")
    assert np.array_equal(mine["u"], its["u"]) and np.array_equal(mine["y"], its["y"])


def test_pgnn2_beats_the_friction_compensator_on_the_nominal_reference(study, chain):
    _, _, results = study
    mae = results["mae_um"]
    best = min((n for n in mae if n.startswith("pgnn2-n2-")), key=lambda n: mae[n]["nominal"])
    assert mae[best]["nominal"] < 0.9 * mae["friction"]["nominal"], (best, mae[best], mae["friction"])
    # The four commands' model (3 restarts) too.
    assert chain["eval"]["mae_um"]["nominal"] < 0.9 * mae["friction"]["nominal"]
    # And the friction compensator beats no feedforward by far.
    assert mae["friction"]["nominal"] < 0.5 * mae["none"]["nominal"]


def test_the_x_rows_beat_both_friction_compensators_on_all_three_references(study):
    _, stdout, results = study
    mae = results["mae_um"]
    for kind in ("pgnn1x", "pgnn2x"):
        best = min((n for n in mae if n.startswith(f"{kind}-n2-")), key=lambda n: mae[n]["nominal"])
        for ref in ("nominal", "fast", "slow"):
            for friction in ("friction", "friction-x"):
                assert mae[best][ref] < mae[friction][ref], (best, ref, friction, mae[best], mae[friction])
    assert "With the x rows" in stdout


def test_pgnn_evaluate_of_a_study_fmu_gives_its_results_json_entry(pgnn, study, motor8, tmp_path):
    d, _, results = study
    out = tmp_path / "friction.json"
    run(pgnn, "evaluate", "--plant", motor8, "--controller", d / "fmus" / "PgnnController-friction.fmu", "--json", out)
    assert json.loads(out.read_text())["mae_um"] == results["mae_um"]["friction"]


# ----------------------------------------------------------------------------- bad input


def test_a_plant_with_two_real_inputs_is_ambiguous_and_lists_them(pgnn, fmus, plants, tmp_path):
    fmu = plants["extra_input"]
    for cmd in (["identify", "--plant", fmu, "--out", tmp_path / "x.csv"], ["study", "--plant", fmu, "--quick", "--out", tmp_path / "s"]):
        refused(pgnn, *cmd, expected="Motor8ExtraInput.fmu: which input is the force is ambiguous: it has the Real inputs F, load_force; name it with --input NAME")


def test_a_plant_that_needs_inputs_besides_the_force_lists_them(pgnn, fmus, plants, tmp_path):
    refused(
        pgnn, "identify", "--plant", plants["extra_input"], "--input", "F", "--out", tmp_path / "x.csv",
        expected="Motor8ExtraInput.fmu needs inputs the loop does not drive: load_force (Real, start 0) (besides the force input F)",
    )


def test_a_plant_without_a_real_output_is_refused(pgnn, fmus, plants, tmp_path, chain):
    refused(
        pgnn, "evaluate", "--plant", plants["no_real_output"], "--controller", chain["fmu"],
        expected="Motor8NoRealOutput.fmu: no Real output for the position (its outputs: x_counts (Integer, no start value))",
    )


def test_a_plant_without_a_real_input_is_refused(pgnn, fmus, tmp_path):
    """The C first-order FMU of the cosim tests with its input declared Integer."""
    import xml.etree.ElementTree as ET

    from cosim_tools import C_FMU_DIR, compile_c_fmu

    md = ET.parse(C_FMU_DIR / "modelDescription.xml")
    for v in md.getroot().iter("ScalarVariable"):
        if v.get("causality") == "input":
            real = v.find("Real")
            v.remove(real)
            ET.SubElement(v, "Integer", {"start": "0"})
            v.set("variability", "discrete")
            v.set("valueReference", "99")
    md.write(tmp_path / "modelDescription.xml", xml_declaration=True, encoding="UTF-8")
    fmu = compile_c_fmu(C_FMU_DIR / "first_order.c", tmp_path / "modelDescription.xml", tmp_path, "IntegerInput")
    refused(pgnn, "identify", "--plant", fmu, "--out", tmp_path / "x.csv", expected="IntegerInput.fmu: no Real input for the force (its inputs: u (Integer, start 0))")


@pytest.mark.parametrize(
    "args, expected",
    [
        (["--input", "force"], 'Motor8.fmu: no variable "force"; its Real inputs: F'),
        (["--output", "F"], 'Motor8.fmu: "F" is a Real input, not a Real output; its Real outputs: x, v'),
        (["--output", "m"], 'Motor8.fmu: "m" is a Real parameter, not a Real output; its Real outputs: x, v'),
    ],
)
def test_unknown_or_wrong_variable_names_list_the_candidates(pgnn, fmus, motor8, tmp_path, args, expected):
    refused(pgnn, "identify", "--plant", motor8, *args, "--out", tmp_path / "x.csv", expected=expected)


def test_a_diverging_loop_is_stopped_at_the_named_bound_with_advice(pgnn, fmus, motor8, tmp_path):
    err = refused(
        pgnn, "identify", "--plant", motor8, "--fb-gain", "1e6", "--out", tmp_path / "x.csv",
        expected="the closed loop of Motor8.fmu and PgnnController.fmu diverges: at t = ",
    )
    assert "exceeds the bound 0.5 m (10 times the reference's stroke), so the run was stopped" in err, err
    assert "--mass M" in err and "--fb-gain G" in err, err
    assert not (tmp_path / "x.csv").exists()


def test_a_model_sets_the_export_s_sample_time_and_a_mismatch_is_refused_at_evaluate(pgnn, fmus, motor8, tmp_path):
    # Identified at a 2e-4 s step, the data and the model are at 2e-4 s ...
    ident, model = tmp_path / "slow.csv", tmp_path / "slow.json"
    run(pgnn, "identify", "--plant", motor8, *FEEDBACK, "--step", "2e-4", "--cycles", 1, "--out", ident)
    assert read_csv(ident)["time"][1] == 2e-4
    run(pgnn, "train", "--kind", "pgnn2", "--restarts", 1, "--data", ident, "--out", model)
    assert json.loads(model.read_text())["network"]["ts"] == 2e-4
    # ... and the export samples at it.
    run(pgnn, "export", "--model", model, *FEEDBACK, "--out", tmp_path / "C.fmu")
    with zipfile.ZipFile(tmp_path / "C.fmu") as z:
        assert json.loads(z.read("resources/defaults.json"))["ts"] == 2e-4
    # A controller FMU that ships such a model with another ts (resources edited by hand).
    fmu = tmp_path / "Edited.fmu"
    with zipfile.ZipFile(fmus[1]) as src, zipfile.ZipFile(fmu, "w") as dst:
        for item in src.infolist():
            data = model.read_bytes() if item.filename == "resources/feedforward.json" else src.read(item)
            dst.writestr(item, data)
    refused(
        pgnn, "evaluate", "--plant", motor8, "--controller", fmu,
        expected="the model it ships (resources/feedforward.json) was made for ts = 0.0002 s, but the controller",
    )


def test_the_study_s_extrapolation_needs_the_machine_s_envelope(pgnn, fmus, motor8, tmp_path):
    refused(pgnn, "study", "--plant", motor8, "--extrapolation", "--out", tmp_path / "s",
            expected="--extrapolation requires the operating envelope: --envelope-velocity V --envelope-acceleration A")
    refused(pgnn, "study", "--plant", motor8, "--envelope-velocity", "0.2", "--out", tmp_path / "s",
            expected="--envelope-* declare the envelope of --extrapolation, which is not given")
    refused(pgnn, "study", "--plant", motor8, *ENVELOPE[:-1], "0", "--out", tmp_path / "s",
            expected="invalid parameter `envelope acceleration` = 0: must be finite and > 0")
    refused(pgnn, "study", "--plant", motor8, *ENVELOPE, "--compliance-envelope", "-1", "--out", tmp_path / "s",
            expected="invalid --compliance-envelope `-1`: expected a number >= 0 or `auto`")
