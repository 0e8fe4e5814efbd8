"""examples/own_motor.ipynb runs from start to end (nbclient, in a temporary folder, on a
Motor8 built for it, with few restarts), so the notebook never rots."""

import os

import pytest

from conftest import ROOT
from cosim_tools import build_motor8

NOTEBOOK = ROOT / "examples" / "own_motor.ipynb"


def test_the_own_motor_notebook_runs(tmp_path, fmus):
    pytest.importorskip("pgnn_fmu", reason="pgnn_fmu is not installed (scripts/setup.sh installs it)")
    nbformat = pytest.importorskip("nbformat")
    from nbclient import NotebookClient

    plant = build_motor8(tmp_path)
    nb = nbformat.read(NOTEBOOK, as_version=4)
    env = {"PGNN_PLANT": str(plant), "PGNN_RESTARTS": "3", "PGNN_FMU_DIR": str(fmus[1].parent), "MPLBACKEND": "Agg"}
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    assert (tmp_path / "Motor8Pgnn2.fmu").exists() and (tmp_path / "motor8_pgnn2.json").exists()
    assert (tmp_path / "tracking_errors.png").stat().st_size > 10_000
    outputs = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    assert "PGNN-II: nominal MAE" in outputs, outputs
