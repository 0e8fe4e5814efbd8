"""Motor8, the 8 kg linear motor written in C (tests/plants/motor8), in fmpy: it validates,
integrates exactly where the motion has a closed form, sticks below the static friction,
does not depend on the communication step, refuses bad input with a logged reason, and
PgnnController.fmu with the feedback gain for 8 kg tracks the nominal reference on it.

Parameters (the FMU's start values): m = 8 kg, fv = 12 N s/m, fc = 3.5 N, fs = 5 N,
vs = 4 mm/s, cogging 0.3 N and 0.1 N (second harmonic, phase 0.7 rad) at a 16 mm pitch."""

import math
import shutil
from ctypes import byref

import numpy as np
import pytest
from fmpy import simulate_fmu

from cosim_tools import MOTOR8_VARIANTS, NOMINAL_CYCLE, build_motor8, fmpy_plant_loop

M, FV, FC, FS, VS = 8.0, 12.0, 3.5, 5.0, 4e-3
COG_A1, COG_A2, PITCH, PHASE2 = 0.3, 0.1, 0.016, 0.7
TAU = M / FV


def cogging(x):
    k = 2 * math.pi / PITCH
    return COG_A1 * math.sin(k * x) + COG_A2 * math.sin(2 * k * x + PHASE2)


@pytest.fixture(scope="module")
def motor8_dir(tmp_path_factory):
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` (scripts/setup.sh installs gcc)")
    return tmp_path_factory.mktemp("motor8")


@pytest.fixture(scope="module")
def motor8(motor8_dir):
    return build_motor8(motor8_dir)


class Run:
    """One Motor8 instance driven step by step with fmpy's FMU2Slave; the FMU's log
    messages are collected in `messages`."""

    def __init__(self, fmu, start=None, name="motor8"):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, defaultCallbacks
        from fmpy.logging import addLoggerProxy

        self.messages = []

        def logger(env, instance, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self.callbacks.freeMemory = defaultCallbacks.freeMemory
        addLoggerProxy(byref(self.callbacks))
        md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.s.instantiate(callbacks=self.callbacks)
        self.s.setupExperiment(startTime=0.0)
        for k, v in (start or {}).items():
            self.s.setReal([self.vr[k]], [float(v)])
        self.s.enterInitializationMode()
        self.t = 0.0

    def init(self):
        self.s.exitInitializationMode()
        return self

    def get(self, *names):
        return self.s.getReal([self.vr[n] for n in names])

    def step(self, force, h):
        self.s.setReal([self.vr["F"]], [float(force)])
        self.s.doStep(self.t, h)
        self.t += h

    def close(self):
        self.s.terminate()
        self.s.freeInstance()


@pytest.mark.parametrize("variant", list(MOTOR8_VARIANTS), ids=lambda v: v or "Motor8")
def test_fmpy_validate_finds_no_problems(motor8_dir, fmpy_command, variant):
    import subprocess

    fmu = build_motor8(motor8_dir, variant)
    out = subprocess.run([fmpy_command, "validate", str(fmu)], capture_output=True, text=True)
    assert "No problems found." in out.stdout, out.stdout + out.stderr


def test_variants_declare_an_extra_input_or_no_real_output(motor8_dir):
    from fmpy import read_model_description

    def described(variant):
        md = read_model_description(str(build_motor8(motor8_dir, variant)))
        return {(v.name, v.type, v.causality) for v in md.modelVariables if v.causality in ("input", "output")}

    assert described(None) == {("F", "Real", "input"), ("x", "Real", "output"), ("v", "Real", "output")}
    assert described("extra_input") == described(None) | {("load_force", "Real", "input")}
    assert described("no_real_output") == {("F", "Real", "input"), ("x_counts", "Integer", "output")}


@pytest.mark.parametrize("h", [1e-4, 1e-3])
def test_a_constant_force_above_breakaway_gives_the_analytic_free_response(motor8, h):
    """Cogging off, fs = fc (no Stribeck term): m dv/dt = F - fc - fv v from rest."""
    force = 20.0
    res = simulate_fmu(
        str(motor8),
        start_values={"fs": FC, "cog_a1": 0.0, "cog_a2": 0.0, "F": force},
        output=["x", "v"],
        stop_time=1.0,
        output_interval=h,
        step_size=h,
    )
    t = res["time"]
    vinf = (force - FC) / FV
    x_exact = vinf * (t - TAU * (1.0 - np.exp(-t / TAU)))
    v_exact = vinf * (1.0 - np.exp(-t / TAU))
    assert len(t) == round(1.0 / h) + 1
    dx, dv = np.max(np.abs(res["x"] - x_exact)), np.max(np.abs(res["v"] - v_exact))
    assert dx < 1e-9 and dv < 1e-9, (dx, dv)
    assert res["x"][-1] > 0.6  # it moved
    print(f"\nh = {h}: max |x - exact| = {dx:.1e} m, max |v - exact| = {dv:.1e} m/s")


def test_a_mover_that_comes_to_rest_stops_where_the_analytic_solution_does_and_sticks(motor8):
    """20 N for 0.3 s, then 0 N (below fc = fs): it slides to rest at
    t* = tau ln(1 + v1 fv / fc) after the switch and stays there, v = 0 exactly."""
    h, force, t1 = 1e-4, 20.0, 0.3
    run = Run(motor8, {"fs": FC, "cog_a1": 0.0, "cog_a2": 0.0}).init()
    xs, vs = [], []
    for k in range(10_000):
        run.step(force if k < round(t1 / h) else 0.0, h)
        x, v = run.get("x", "v")
        xs.append(x)
        vs.append(v)
    run.close()
    vinf = (force - FC) / FV
    v1 = vinf * (1.0 - math.exp(-t1 / TAU))
    x1 = vinf * (t1 - TAU * (1.0 - math.exp(-t1 / TAU)))
    t_stop = TAU * math.log(1.0 + v1 * FV / FC)
    x_stop = x1 + (v1 + FC / FV) * TAU * (1.0 - math.exp(-t_stop / TAU)) - FC / FV * t_stop
    k_stop = math.ceil((t1 + t_stop) / h)  # the first step that ends after the stop
    assert all(v > 0 for v in vs[: k_stop - 2]), "slides until the stop"
    assert all(v == 0.0 for v in vs[k_stop:]), "at rest exactly from the stop on"
    assert len(set(xs[k_stop:])) == 1, "and stuck there"
    assert abs(xs[-1] - x_stop) < 1e-9, (xs[-1], x_stop)
    print(f"\nrest at t = {t1 + t_stop:.6f} s, x = {x_stop:.9f} m; |x - exact| = {abs(xs[-1] - x_stop):.1e} m")


@pytest.mark.parametrize("x0", [0.0, 0.0031, -0.0127])
def test_at_rest_a_force_below_static_friction_does_not_move_it(motor8, x0):
    """The full plant (Stribeck, cogging): |F - cogging(x0)| <= fs sticks, just above
    it breaks away."""
    margin = 0.01
    for sign in (1.0, -1.0):
        hold = cogging(x0) + sign * (FS - margin)
        res = simulate_fmu(str(motor8), start_values={"x0": x0, "F": hold}, output=["x", "v"], stop_time=1.0, output_interval=1e-3)
        assert np.all(res["x"] == x0) and np.all(res["v"] == 0.0), (x0, sign)
        # Just above, it breaks away (slowly: the net force is 0.01 N until the Stribeck
        # friction drops) and keeps sliding.
        push = cogging(x0) + sign * (FS + margin)
        res = simulate_fmu(str(motor8), start_values={"x0": x0, "F": push}, output=["x", "v"], stop_time=0.5, output_interval=1e-3)
        assert np.all(sign * np.diff(res["x"]) >= 0) and sign * res["v"][-1] > 0, (x0, sign)
        assert sign * (res["x"][-1] - x0) > 1e-4, (x0, sign, res["x"][-1])


def stick_slip_drive(k_ms):
    """A force held per millisecond that reverses the motion and passes through rest
    (stick phases, break-aways, reversals): 0 .. 2 s."""
    t = 1e-3 * k_ms
    return 9.0 * math.sin(2 * math.pi * 1.3 * t) + 3.0 * math.sin(2 * math.pi * 4.1 * t + 0.4)


def drive(fmu, h, start=None, seconds=2.0):
    """x and v at every millisecond, with the force of stick_slip_drive held per ms."""
    run = Run(fmu, start).init()
    per_ms = round(1e-3 / h)
    out = []
    for k in range(round(seconds * 1e3)):
        f = stick_slip_drive(k)
        for _ in range(per_ms):
            run.step(f, h)
        out.append(run.get("x", "v"))
    run.close()
    return np.array(out)


def test_results_do_not_depend_on_the_communication_step(motor8):
    fine = drive(motor8, 1e-4)
    coarse = drive(motor8, 1e-3)
    stuck = np.sum(fine[:, 1] == 0.0)
    reversals = np.sum(np.diff(np.sign(fine[:, 1])) != 0)
    assert stuck > 50 and reversals >= 6, (stuck, reversals)  # the drive exercises stick-slip
    assert np.ptp(fine[:, 0]) > 5e-3  # and moves millimetres
    dx, dv = np.max(np.abs(fine[:, 0] - coarse[:, 0])), np.max(np.abs(fine[:, 1] - coarse[:, 1]))
    assert dx < 1e-12 and dv < 1e-10, (dx, dv)
    # The substep itself: 1e-5 s against 1e-6 s.
    finer = drive(motor8, 1e-3, {"max_substep": 1e-6})
    ex = np.max(np.abs(finer[:, 0] - fine[:, 0]))
    assert ex < 1e-9, ex
    print(f"\n1e-4 vs 1e-3 s steps: max |dx| = {dx:.1e} m, |dv| = {dv:.1e} m/s; substep 1e-5 vs 1e-6 s: max |dx| = {ex:.1e} m ({stuck} ms at rest, {reversals} sign changes of v)")


def test_bad_input_is_refused_with_a_logged_reason_and_loses_nothing(motor8):
    from fmpy.fmi1 import FMICallException

    run = Run(motor8).init()
    run.step(10.0, 1e-3)
    before = run.get("x", "v")
    for bad in (math.nan, math.inf):
        with pytest.raises(FMICallException):
            run.s.setReal([run.vr["F"]], [bad])
        assert run.messages[-1][2] == f"fmi2SetReal: F = {'nan' if math.isnan(bad) else 'inf'} is not finite"
    with pytest.raises(FMICallException):
        run.s.setReal([run.vr["m"]], [9.0])
    assert run.messages[-1][2] == "fmi2SetReal: m is a fixed parameter and cannot be set after initialization"
    with pytest.raises(FMICallException):
        run.s.doStep(run.t, 0.0)
    assert "communicationStepSize must be > 0" in run.messages[-1][2]
    with pytest.raises(FMICallException):
        run.s.doStep(run.t, 1e5)  # 1e10 substeps: refused, not run for hours
    assert run.messages[-1][2] == "fmi2DoStep: communicationStepSize 100000 needs more than 1e+09 substeps of max_substep = 1e-05"
    with pytest.raises(FMICallException):
        run.s.getReal([99])
    assert run.messages[-1][2] == "fmi2GetReal: unknown Real value reference 99"
    assert run.get("x", "v") == before
    run.step(10.0, 1e-3)  # still steps, with the last good force
    assert run.get("x")[0] > before[0]
    run.close()
    for start, reason in [({"fs": 3.0}, "fs = 3 must be >= fc = 3.5"), ({"m": 0.0}, "m = 0 must be > 0"), ({"max_substep": -1e-5}, "max_substep = -1e-05 must be > 0")]:
        run = Run(motor8, start)
        with pytest.raises(FMICallException):
            run.s.exitInitializationMode()
        assert run.messages[-1][2] == f"fmi2ExitInitializationMode: {reason}", run.messages
        run.s.freeInstance()


def test_the_controller_fmu_tracks_the_nominal_reference_on_motor8(motor8, fmus):
    """PgnnController.fmu, feedforward none, fb_gain = m (2 pi 5 Hz)^2 / 3 for 8 kg: one
    nominal back-and-forth motion and a short rest after it."""
    _, controller = fmus
    gain = M * (2 * math.pi * 5.0) ** 2 / 3
    steps = NOMINAL_CYCLE + 2000
    out = fmpy_plant_loop(
        motor8,
        controller,
        steps,
        plant_input="F",
        plant_output="x",
        controller_start={"feedforward": "none", "fb_gain": gain, "fb_bandwidth": 5.0},
    )
    e = out["e"]
    assert np.allclose(out["r"] - out["y"], e, rtol=0, atol=1e-15)
    assert abs(np.max(out["r"]) - 0.05) < 1e-9  # the nominal stroke
    mae, worst = np.mean(np.abs(e[:NOMINAL_CYCLE])), np.max(np.abs(e))
    # Without feedforward the friction (fc / K = 1.3 mm) and the acceleration dominate.
    assert 1e-4 < mae < 2e-3, mae
    assert worst < 5e-3, worst
    assert abs(out["y"][-1]) < 2e-3  # back near the start
    print(f"\nMotor8 with PgnnController (feedforward none, fb_gain {gain:.1f} N/m, 5 Hz): MAE {mae * 1e6:.1f} um, max |e| {worst * 1e6:.1f} um")
