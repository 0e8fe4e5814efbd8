"""The FMUs in fmpy, the reference FMI importer: validation, each FMU alone, and the
closed loop against the in-process Rust loop."""

import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import resource
from fmi_loop import closed_loop, start_values

H = 1e-4
NOMINAL_CYCLE = 39_340  # samples of one nominal back-and-forth motion


@pytest.mark.parametrize("which", [0, 1], ids=["ClmPlant", "PgnnController"])
def test_fmpy_validate_finds_no_problems(fmus, fmpy_command, which):
    out = subprocess.run([fmpy_command, "validate", str(fmus[which])], capture_output=True, text=True)
    assert "No problems found." in out.stdout, out.stdout + out.stderr


def test_plant_alone_matches_the_analytic_solution(fmus):
    """Coulomb plus viscous friction only, constant force: m dv/dt = F - fc - fv v."""
    plant, _ = fmus
    m, fc, fv, force = 19.96, 8.72, 41.22, 30.0
    t = np.arange(0.0, 1.0 + H / 2, H)
    signal = np.array(list(zip(t, np.full_like(t, force))), dtype=[("time", np.float64), ("u", np.float64)])
    res = simulate_fmu(
        str(plant),
        start_values={"fs": fc, "c1": 0.0, "ripple_a1": 0.0},
        input=signal,
        output=["y", "v"],
        stop_time=1.0,
        output_interval=H,
    )
    tau, vinf = m / fv, (force - fc) / fv
    y_exact = vinf * (res["time"] - tau * (1.0 - np.exp(-res["time"] / tau)))
    v_exact = vinf * (1.0 - np.exp(-res["time"] / tau))
    assert len(res) == len(t)
    assert np.max(np.abs(res["y"] - y_exact)) < 1e-10
    assert np.max(np.abs(res["v"] - v_exact)) < 1e-10
    assert res["y"][-1] > 0.2  # it moved


def test_controller_alone_with_a_y_input(fmus):
    """Feedforward none, a measured y given as input: e = r - y, u = u_fb, the reference
    is the nominal move (0.05 m reached after 1.0165 s).

    fmpy records the outputs after each doStep, before it applies the next input, so the
    row at t_k holds r(t_k) (the controller has moved to sample k) and y(t_{k-1})."""
    _, ctrl = fmus
    t = np.arange(0.0, 1.5 + H / 2, H)
    y = 1e-5 * np.sin(2 * np.pi * 3 * t)
    signal = np.array(list(zip(t, y)), dtype=[("time", np.float64), ("y", np.float64)])
    res = simulate_fmu(
        str(ctrl),
        start_values=start_values(ctrl, {"feedforward": "none"}),
        input=signal,
        output=["u", "u_ff", "u_fb", "r", "e"],
        stop_time=1.5,
        output_interval=H,
    )
    y_at = np.interp(res["time"], t, y)
    assert np.max(np.abs(res["e"][1:] - (res["r"][1:] - y_at[:-1]))) < 1e-15
    assert np.all(res["u_ff"] == 0.0)
    assert np.all(res["u"] == res["u_fb"])
    end_of_move = int(round(1.0165 / H))
    assert res["r"][end_of_move] == 0.05 and res["r"][0] == 0.0
    assert np.all(np.diff(res["r"][: end_of_move + 1]) >= 0)
    assert np.max(np.abs(res["u_fb"])) > 10.0  # the PID reacts to the error


@pytest.fixture(scope="module")
def in_process(pgnn, fmus, tmp_path_factory):
    """The in-process Rust loop with the controller FMU's own friction model file."""
    d = tmp_path_factory.mktemp("loop")
    model = resource(fmus[1], "friction.json", d)
    csv = d / "loop.csv"
    subprocess.run([str(pgnn), "loop", "--feedforward", "friction", "--model-file", str(model), "--out", str(csv)], check=True)
    return np.genfromtxt(csv, delimiter=",", names=True)


@pytest.fixture(scope="module")
def fmpy_loop(fmus):
    return closed_loop(*fmus, NOMINAL_CYCLE, controller_start={"feedforward": "friction"})


def test_fmpy_closed_loop_reproduces_the_in_process_loop(in_process, fmpy_loop):
    assert len(in_process) == NOMINAL_CYCLE
    dy = np.max(np.abs(fmpy_loop["y"] - in_process["y"]))
    du = np.max(np.abs(fmpy_loop["u"] - in_process["u"]))
    assert dy <= 1e-12, f"max |y_fmpy - y_rust| = {dy:e} m"
    assert du <= 1e-6, f"max |u_fmpy - u_rust| = {du:e} N"
    # Bit for bit, in fact: the same code on the same inputs.
    assert np.array_equal(fmpy_loop["y"], in_process["y"])
    assert np.array_equal(fmpy_loop["u_ff"], in_process["u_ff"])
    # And it is a real tracking run: the MAE of the friction compensator.
    mae = np.mean(np.abs(fmpy_loop["e"]))
    assert 1e-6 < mae < 20e-6


def test_external_reference_mode_equals_the_internal_reference(fmus, fmpy_loop):
    """Feeding the internal reference one sample ahead through r_next reproduces the run."""
    r = fmpy_loop["r"]
    steps = 5000
    r_next = np.append(r[1 : steps + 1], r[steps])
    ext = closed_loop(*fmus, steps, controller_start={"feedforward": "friction", "trajectory": "external"}, r_next=r_next)
    assert np.array_equal(ext["r"], r[:steps])
    assert np.array_equal(ext["y"], fmpy_loop["y"][:steps])
    assert np.array_equal(ext["u"], fmpy_loop["u"][:steps])


def test_string_parameters_select_the_feedforward(fmus):
    mass = closed_loop(*fmus, 2000, controller_start={"feedforward": "mass"})
    none = closed_loop(*fmus, 2000, controller_start={"feedforward": "none"})
    assert np.all(none["u_ff"] == 0.0)
    # During the jerk phase mass feedforward is m * acceleration, tens of newtons.
    assert np.max(np.abs(mass["u_ff"])) > 50.0
