"""FMUs this project did not write, in our master (`pgnn simulate`) and in fmpy: the C
first-order lag of cosim/tests/c_fmu compiled here, and the same lag written as a
PythonFMU class and built with `pythonfmu build`. Both integrate
dx/dt = (k*u - x)/T exactly for an input held over the step, so with a constant u they
follow x(t) = k*u + (x0 - k*u) exp(-t/T)."""

import os
import shutil
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from cosim_tools import build_c_fmu, build_python_fmu, first_order_exact, libpython, pgnn_simulate, python_host_env, write_ssd

K, U, T, X0 = 3.0, 2.0, 0.05, 0.5
STEP, STOP = 1e-3, 1.0
STARTS = {"k": K, "u": U, "T": T, "x0": X0}
LAG = [("u", "input"), ("y", "output")]


@pytest.fixture(scope="module")
def c_fmu(tmp_path_factory):
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` (scripts/setup.sh installs gcc)")
    return build_c_fmu(tmp_path_factory.mktemp("c_fmu"))


@pytest.fixture(scope="module")
def py_fmu(tmp_path_factory):
    try:
        import pythonfmu  # noqa: F401
    except ImportError as e:
        pytest.skip(f"pythonfmu is not installed ({e}); scripts/setup.sh installs it from PyPI")
    if libpython() is None:
        pytest.skip("this Python has no shared libpython to preload into a non-Python host")
    return build_python_fmu(tmp_path_factory.mktemp("py_fmu"))


def alone(tmp_path, fmu):
    """An SSD with just that FMU as component `lag`, the FMU beside it."""
    shutil.copy(fmu, tmp_path / fmu.name)
    return write_ssd(tmp_path / "Lag.ssd", "Lag", [("lag", fmu.name, LAG)], stop_time=STOP)


def sets():
    return [a for k, v in STARTS.items() for a in ("--set", f"lag.{k}={v}")]


def fmpy_run(fmu, validate=True):
    return simulate_fmu(str(fmu), start_values=STARTS, output=["y"], stop_time=STOP, output_interval=STEP, validate=validate)


def check(ours, ref):
    t = ours["time"]
    assert len(t) == len(ref) == round(STOP / STEP) + 1
    assert np.max(np.abs(t - ref["time"])) < 1e-12
    exact = first_order_exact(K, U, T, X0, t)
    d_ref = np.max(np.abs(ours["lag.y"] - ref["y"]))
    d_exact = np.max(np.abs(ours["lag.y"] - exact))
    assert d_ref <= 1e-12, d_ref
    assert d_exact <= 1e-12, d_exact
    assert abs(ours["lag.y"][-1] - K * U) < 1e-6  # it got there
    return d_ref, d_exact


def test_c_fmu_in_pgnn_and_in_fmpy(pgnn, c_fmu, tmp_path):
    ours = pgnn_simulate(pgnn, alone(tmp_path, c_fmu), tmp_path / "c.csv", "--step", STEP, *sets(), record=["lag.y"])
    d_ref, d_exact = check(ours, fmpy_run(c_fmu))
    print(f"\nC FMU: max |pgnn - fmpy| = {d_ref:.1e}, max |pgnn - exact| = {d_exact:.1e}")


def test_python_fmu_in_pgnn_and_in_fmpy(pgnn, py_fmu, tmp_path):
    # pythonfmu 0.7.0 leaves the output y out of ModelStructure/InitialUnknowns (an FMI 2.0
    # rule fmpy's validation also reports); our master names the rule unless --lenient.
    ssd = alone(tmp_path, py_fmu)
    run = subprocess.run([str(pgnn), "simulate", str(ssd), "--quiet", "--out", str(tmp_path / "strict.csv")], capture_output=True, text=True, env=python_host_env())
    assert run.returncode != 0 and "InitialUnknowns" in run.stderr, run.stderr
    ours = pgnn_simulate(pgnn, ssd, tmp_path / "py.csv", "--lenient", "--step", STEP, *sets(), record=["lag.y"], env=python_host_env())
    d_ref, d_exact = check(ours, fmpy_run(py_fmu, validate=False))
    print(f"\npythonfmu FMU: max |pgnn - fmpy| = {d_ref:.1e}, max |pgnn - exact| = {d_exact:.1e}")


def test_python_fmu_needs_libpython_preloaded_in_our_master(pgnn, py_fmu, tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    run = subprocess.run([str(pgnn), "simulate", str(alone(tmp_path, py_fmu)), "--lenient", "--quiet", "--out", str(tmp_path / "x.csv")], capture_output=True, text=True, env=env)
    assert run.returncode != 0
    assert "undefined symbol" in run.stderr and "Py" in run.stderr, run.stderr


def test_c_and_python_fmus_in_one_system(pgnn, c_fmu, py_fmu, tmp_path):
    """c.y -> py.u in series, Gauss-Seidel: neither lag feeds through, so py.u at t_k is
    c.y at t_k and both follow the exact sampled-data recurrence."""
    for f in (c_fmu, py_fmu):
        shutil.copy(f, tmp_path / f.name)
    ssd = write_ssd(tmp_path / "Chain.ssd", "Chain", [("c", c_fmu.name, LAG), ("py", py_fmu.name, LAG)], [("c.y", "py.u")], stop_time=STOP)
    args = ["--lenient", "--step", STEP, "--set", "c.u=2", "--set", "c.T=0.05", "--set", "py.k=-1", "--set", "py.T=0.02"]
    ours = pgnn_simulate(pgnn, ssd, tmp_path / "chain.csv", *args, record=["c.y", "py.u", "py.y"], env=python_host_env())
    n = len(ours["time"])
    c, p = np.empty(n), np.empty(n)
    c[0] = p[0] = 0.0
    ec, ep = np.exp(-STEP / 0.05), np.exp(-STEP / 0.02)
    for i in range(n - 1):
        c[i + 1] = 2.0 + (c[i] - 2.0) * ec
        p[i + 1] = -c[i] + (p[i] + c[i]) * ep
    assert np.array_equal(ours["py.u"], ours["c.y"])
    assert np.max(np.abs(ours["c.y"] - c)) <= 1e-12
    assert np.max(np.abs(ours["py.y"] - p)) <= 1e-12
    assert ours["py.y"][-1] < -1.9
