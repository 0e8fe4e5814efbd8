"""`pgnn reproduce --quick` through the FMUs: the paper's claims hold on its results; and
`pgnn study --plant ClmPlant.fmu --quick`, the same study reached as a user's plant,
gives the same results.json (so the same seeds give the same results)."""

import json
import subprocess

import pytest

PRESETS = ("nominal", "fast", "slow")


@pytest.fixture(scope="module")
def runs(pgnn, fmus, tmp_path_factory):
    """[reproduce, study on ClmPlant.fmu] output folders."""
    plant, controller = fmus
    reproduce, study = tmp_path_factory.mktemp("reproduce"), tmp_path_factory.mktemp("study")
    subprocess.run([str(pgnn), "reproduce", "--quick", "--out", str(reproduce), "--fmu-dir", str(plant.parent)], check=True)
    subprocess.run([str(pgnn), "study", "--plant", str(plant), "--controller", str(controller), "--quick", "--out", str(study)], check=True)
    return [reproduce, study]


def best_of(mae, kind):
    """The paper's "PGNN-I" etc.: n = 2 ("n = 2 yields better tracking performance"),
    activation chosen by tracking on the nominal reference."""
    assert len([n for n in mae if n.startswith(kind + "-")]) == 4
    names = [n for n in mae if n.startswith(kind + "-n2-")]
    return min(names, key=lambda n: mae[n]["nominal"])


def by_validation(results):
    """The numbers the paper's selection rule (validation MSE, with the guard) gives:
    the tables of the study before closed-loop selection."""
    mae, mse = dict(results["mae_um"]), dict(results["mse_n2"])
    for name, sel in results["selection"].items():
        mae[name] = sel["by_validation"]["mae_um"]
        mse[name] = sel["by_validation"]["test_mse_n2"]
    return mae, mse


def test_the_papers_claims_hold_on_the_quick_run_with_the_papers_selection(runs):
    results = json.loads((runs[0] / "results.json").read_text())
    mae, mse = by_validation(results)
    for name in ["none", "mass", "friction"] + [f"{k}-n{n}-{a}" for k in ("nnarx", "pgnn1", "pgnn2") for n in (2, 4) for a in ("relu", "tanh")]:
        assert name in mse and name in mae, name
        assert all(mae[name][p] > 0 for p in PRESETS)
    p1, p2, nnarx = best_of(mae, "pgnn1"), best_of(mae, "pgnn2"), best_of(mae, "nnarx")
    # Both PGNNs below 10 um on the nominal reference ...
    assert mae[p1]["nominal"] < 10 and mae[p2]["nominal"] < 10
    # ... at least 20x below mass-acceleration feedforward ...
    assert mae["mass"]["nominal"] >= 20 * max(mae[p1]["nominal"], mae[p2]["nominal"])
    # ... better than the friction compensator on all three references ...
    for p in PRESETS:
        assert mae[p1][p] < mae["friction"][p] and mae[p2][p] < mae["friction"][p], p
    # ... and NNARX clearly worse than the PGNNs.
    for p in PRESETS:
        assert mae[nnarx][p] > 2 * max(mae[p1][p], mae[p2][p]), p
    # Table II: the no-feedforward MSE is of the paper's order, the PGNNs beat the
    # friction compensator one step ahead.
    assert 6e3 < mse["none"] < 1e4
    assert min(mse[n] for n in mse if n.startswith("pgnn")) < mse["friction"]


def test_closed_loop_selection_tracks_the_nominal_reference_at_least_as_well(runs):
    results = json.loads((runs[0] / "results.json").read_text())
    mae, selection = results["mae_um"], results["selection"]
    assert len(selection) == 12
    for name, sel in selection.items():
        assert sel["rule"] == "closed_loop"
        cl, v = sel["by_closed_loop"], sel["by_validation"]
        if cl is None:  # no candidate passed the guard: the validation rule's fallback
            assert mae[name] == v["mae_um"], name
            continue
        # The candidate's run through the packaged controller with model_file is the
        # tables' run through its exported FMU, bit for bit.
        assert cl["nominal_selection_mae_um"] == mae[name]["nominal"], name
        assert cl["mae_um"] == mae[name]
        # The validation rule's choice was among the candidates ranked.
        assert v["mae_um"]["nominal"] >= cl["mae_um"]["nominal"], name
        if name.startswith("pgnn"):
            # No selected PGNN tracks the identification reference worse than the
            # friction compensator (the validation rule's choices did, at M = 50).
            assert mae[name]["nominal"] < mae["friction"]["nominal"], name
    p1, p2 = best_of(mae, "pgnn1"), best_of(mae, "pgnn2")
    assert mae[p1]["nominal"] < 10 and mae[p2]["nominal"] < 10
    assert mae["mass"]["nominal"] >= 20 * max(mae[p1]["nominal"], mae[p2]["nominal"])


def test_the_run_writes_report_models_fmus_and_figures(runs):
    d = runs[0]
    report = (d / "report.md").read_text()
    assert "Table II" in report and "Table III" in report and "holds" in report
    assert "## Selection rules" in report and "closed-loop MAE (in force)" in report
    assert not list((d / "fmus" / "candidates").glob("*.json")), "candidates' model files are removed"
    assert (d / "models" / "pgnn2-n2-tanh.json").exists()
    assert (d / "fmus" / "PgnnController-pgnn2-n2-tanh.fmu").exists()
    for fig in ("feedforward_nominal.png", "tracking_errors_nominal.png", "tracking_errors.png", "nnarx_constant_velocity.png"):
        assert (d / fig).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", fig


def test_pgnn_study_on_clm_plant_gives_the_results_of_reproduce(runs):
    reproduce, study = (d / "results.json" for d in runs)
    assert study.read_bytes() == reproduce.read_bytes()
    # ClmPlant declares its true parameters, so the study has the ideal feedforward too.
    assert "ideal" in json.loads(study.read_text())["mae_um"]
    assert (runs[1] / "fmus" / "PgnnController-ideal.fmu").exists()
