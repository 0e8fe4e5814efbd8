"""ClmLoop.ssp in our master (`pgnn simulate`, Gauss-Seidel and Jacobi), in process
(`pgnn loop`), in fmpy FMU2Slave loops, and in two independent masters from PyPI: ecos
(ecospy) and libcosim (libcosimpy).

What the data show (one nominal motion, 39 340 steps of 1e-4 s):
- Gauss-Seidel (our default) is the paper's sampled-data loop: the controller's u at t_k
  uses y at t_k. It equals `pgnn loop` and the fmpy loop of tests/fmi_loop.py bit for bit.
- Our Jacobi reads every connected output before setting any input: the plant receives at
  t_k the controller's u computed with the y of t_{k-1} (the controller's state is still
  committed with y at t_k, set before its doStep). So
  plant.u[k] = controller.u[k] + D*(y[k] - y[k-1]), D the PID's direct feedthrough, and
  the loop differs from Gauss-Seidel once the mover moves.
- ecos exchanges exactly like our Jacobi: all four connected values equal ours in every row.
- libcosim's dynamics are also our Jacobi's (y equal in every row), but its observer
  samples after each step and before the new values are transferred: a connected value
  appears at its input one communication step later (plant.u[k+1] = our plant.u[k],
  controller.y[k+1] = our controller.y[k]), and its controller.u at t_k is the value
  handed to the plant (our plant.u[k]).
"""

import subprocess

import numpy as np
import pytest

from conftest import ROOT, resource
from cosim_tools import (
    LOOP_VARIABLES,
    NOMINAL_CYCLE,
    ecos_executable,
    ecos_run,
    fmpy_jacobi_loop,
    libcosim_run,
    pgnn_simulate,
    read_csv,
    relative_error,
    unpack,
)
from fmi_loop import Slave, closed_loop

STOP = "3.934"
REL = 1e-9  # "equal" between masters


@pytest.fixture(scope="module")
def ssp(fmus):
    path = fmus[0].parent / "ClmLoop.ssp"
    if not path.exists():
        subprocess.run(["cargo", "xtask", "fmu"], cwd=ROOT, check=True)
    return path


@pytest.fixture(scope="module")
def gauss_seidel(pgnn, ssp, tmp_path_factory):
    d = tmp_path_factory.mktemp("gs")
    return pgnn_simulate(pgnn, ssp, d / "gs.csv", "--stop-time", STOP)


@pytest.fixture(scope="module")
def jacobi(pgnn, ssp, tmp_path_factory):
    d = tmp_path_factory.mktemp("jacobi")
    return pgnn_simulate(pgnn, ssp, d / "jacobi.csv", "--stop-time", STOP, "--algorithm", "jacobi")


@pytest.fixture(scope="module")
def in_process(pgnn, fmus, tmp_path_factory):
    """`pgnn loop` with the model file the controller FMU uses by default."""
    d = tmp_path_factory.mktemp("loop")
    model = resource(fmus[1], "feedforward.json", d)
    csv = d / "loop.csv"
    subprocess.run([str(pgnn), "loop", "--feedforward", "friction", "--model-file", str(model), "--out", str(csv)], check=True, capture_output=True)
    return read_csv(csv)


@pytest.fixture(scope="module")
def fmpy_gs_loop(fmus):
    return closed_loop(*fmus, NOMINAL_CYCLE)


def test_the_default_feedforward_is_the_friction_compensator(fmus, tmp_path):
    assert resource(fmus[1], "feedforward.json", tmp_path).read_bytes() == resource(fmus[1], "friction.json", tmp_path).read_bytes()


# ----------------------------------------------------------------------------- Gauss-Seidel


def test_gauss_seidel_reproduces_the_in_process_loop_bit_for_bit(gauss_seidel, in_process):
    n = NOMINAL_CYCLE
    assert len(in_process["y"]) == n
    assert len(gauss_seidel["time"]) == n + 1  # t_0 .. t_N, the last point recorded too
    assert np.array_equal(gauss_seidel["time"][:n], in_process["time"])
    assert np.array_equal(gauss_seidel["plant.y"][:n], in_process["y"])
    assert np.array_equal(gauss_seidel["controller.u"][:n], in_process["u"])
    # the u the plant received is the controller's u of the same point
    assert np.array_equal(gauss_seidel["plant.u"], gauss_seidel["controller.u"])
    assert np.array_equal(gauss_seidel["controller.y"], gauss_seidel["plant.y"])
    assert np.max(np.abs(in_process["y"])) > 0.049  # it is the 5 cm motion


def test_gauss_seidel_equals_the_fmpy_loop_bit_for_bit(gauss_seidel, fmpy_gs_loop):
    n = NOMINAL_CYCLE
    assert np.array_equal(gauss_seidel["plant.y"][:n], fmpy_gs_loop["y"])
    assert np.array_equal(gauss_seidel["plant.u"][:n], fmpy_gs_loop["u"])


# ----------------------------------------------------------------------------- Jacobi


def feedthrough_gain(controller_fmu):
    """D of the controller's PID (u_fb = C x + D e): u_fb at t_0, state zero, y = 1e-3."""
    c = Slave(controller_fmu, "d", {"feedforward": "none"})
    c.set("y", 1e-3)
    d = -c.real("u_fb") / 1e-3
    c.close()
    return d


def test_jacobi_hands_the_plant_the_u_of_the_previous_y(jacobi, gauss_seidel, fmus):
    y, pu, cu = jacobi["plant.y"], jacobi["plant.u"], jacobi["controller.u"]
    # Observed after the exchange, the controller already holds y[k] ...
    assert np.array_equal(jacobi["controller.y"], y)
    # ... but the plant got the u computed with y[k-1]: the two differ by D*(y[k] - y[k-1]).
    d = feedthrough_gain(fmus[1])
    assert 500 < d < 600, d
    gap = pu[1:] - cu[1:] - d * (y[1:] - y[:-1])
    assert np.max(np.abs(gap)) < 1e-9, np.max(np.abs(gap))
    assert pu[0] == cu[0]
    # Up to the first move of the mover (stiction) the loops are the same; then they differ.
    first_move = int(np.argmax(gauss_seidel["plant.y"] != 0.0))
    assert first_move == 4
    assert np.array_equal(jacobi["plant.y"][: first_move + 1], gauss_seidel["plant.y"][: first_move + 1])
    assert np.array_equal(pu[:first_move], gauss_seidel["plant.u"][:first_move])
    assert pu[first_move] != gauss_seidel["plant.u"][first_move]
    dy = np.max(np.abs(y - gauss_seidel["plant.y"]))
    assert 1e-8 < dy < 1e-5, dy  # a different loop, of the same motion
    print(f"\nJacobi vs Gauss-Seidel: D = {d:.6f} N/m, max |y_J - y_GS| = {dy:.3e} m")


def test_jacobi_equals_an_fmpy_jacobi_loop_bit_for_bit(jacobi, fmus):
    ref = fmpy_jacobi_loop(*fmus, NOMINAL_CYCLE)
    for name in ("plant.y", "plant.u", "controller.u"):
        assert np.array_equal(jacobi[name][:NOMINAL_CYCLE], ref[name]), name


# ----------------------------------------------------------------------------- ecos


@pytest.fixture(scope="module")
def ecos(ssp):
    try:
        import ecospy  # noqa: F401
    except (ImportError, OSError) as e:  # the wheel or its native library cannot load here
        pytest.skip(f"ecospy cannot be loaded here ({e}); scripts/setup.sh installs it from PyPI")
    return ecos_run(ssp, NOMINAL_CYCLE)


def test_ecos_exchanges_exactly_like_our_jacobi(ecos, jacobi, gauss_seidel):
    n = NOMINAL_CYCLE + 1
    assert len(ecos["time"]) == n
    assert np.max(np.abs(ecos["time"] - jacobi["time"])) < 1e-9  # ecos accumulates t += h
    errors = {name: relative_error(ecos[name], jacobi[name]) for name in LOOP_VARIABLES}
    print(f"\necos vs our Jacobi, max relative error: {errors}")
    for name, err in errors.items():
        assert err <= REL, (name, err)
    # and it is not our Gauss-Seidel loop
    assert relative_error(ecos["plant.u"], gauss_seidel["plant.u"]) > 1e-6


def test_the_ecos_command_runs_the_ssp(ssp, jacobi, tmp_path):
    """`ecos simulate` (the command inside ecospy) on the same ClmLoop.ssp; its CSV
    prints six decimals, so compare to that precision."""
    try:
        exe = ecos_executable()
    except (ImportError, OSError) as e:
        pytest.skip(f"ecospy cannot be loaded here ({e})")
    config = tmp_path / "csv.xml"
    config.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<ecos:CsvConfig xmlns:ecos="http://github.com/Ecos-platform/ecos">'
        '<ecos:components><ecos:component name="plant"><ecos:variable name="y"/><ecos:variable name="u"/></ecos:component>'
        "</ecos:components></ecos:CsvConfig>\n"
    )
    run = subprocess.run(
        [str(exe), "simulate", "--path", str(ssp), "--stopTime", STOP, "--stepSize", "1e-4", "--csvConfig", str(config), "-l", "warn"],
        cwd=tmp_path, capture_output=True, text=True,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    csv = tmp_path / "ClmLoop.csv"
    header = [c.strip() for c in csv.read_text().split("\n", 1)[0].split(",")]
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    y, u = data[:, header.index("plant::y[REAL]")], data[:, header.index("plant::u[REAL]")]
    n = len(y)
    assert n == NOMINAL_CYCLE  # rows at t_0 .. t_{N-1}
    assert np.max(np.abs(y - jacobi["plant.y"][:n])) <= 5e-7 + 1e-12
    assert np.max(np.abs(u - jacobi["plant.u"][:n])) <= 5e-7 + 1e-9


# ----------------------------------------------------------------------------- libcosim


@pytest.fixture(scope="module")
def libcosim(ssp, tmp_path_factory):
    try:
        import libcosimpy.CosimExecution  # noqa: F401
    except (ImportError, OSError) as e:  # libcosimc needs Debian's libtbb12
        pytest.skip(f"libcosimpy cannot be loaded here ({e}); scripts/setup.sh installs it and libtbb12")
    d = unpack(ssp, tmp_path_factory.mktemp("libcosim") / "ClmLoop")
    return libcosim_run(d, NOMINAL_CYCLE)


def test_libcosim_has_our_jacobi_dynamics_with_inputs_one_step_later(libcosim, jacobi, gauss_seidel):
    n = len(libcosim["step"])
    assert n >= NOMINAL_CYCLE  # steps 0 .. N-1 at least (libcosimpy drops the last sample)
    assert np.array_equal(libcosim["step"], np.arange(n))
    assert np.array_equal(libcosim["time_ns"], np.arange(n) * 100_000)
    ours = {k: v[:n] for k, v in jacobi.items()}
    same = {
        "plant.y": relative_error(libcosim["plant.y"], ours["plant.y"]),
        "controller.u vs our plant.u": relative_error(libcosim["controller.u"], ours["plant.u"]),
    }
    shifted = {
        "plant.u[k+1] vs our plant.u[k]": relative_error(libcosim["plant.u"][1:], ours["plant.u"][:-1]),
        "controller.y[k+1] vs our controller.y[k]": relative_error(libcosim["controller.y"][1:], ours["controller.y"][:-1]),
    }
    print(f"\nlibcosim vs our Jacobi, same step: {same}\n  one step later: {shifted}")
    for name, err in {**same, **shifted}.items():
        assert err <= REL, (name, err)
    # At t_0 libcosim shows the plant's u before any transfer (its start value 0).
    assert libcosim["plant.u"][0] == 0.0
    # Unshifted, the inputs do not match: the shift is exactly one step.
    assert relative_error(libcosim["plant.u"], ours["plant.u"]) > 1e-3
    assert relative_error(libcosim["plant.u"][2:], ours["plant.u"][:-2]) > 1e-3
    # And its y is not our Gauss-Seidel y.
    assert relative_error(libcosim["plant.y"], gauss_seidel["plant.y"][:n]) > 1e-6


def test_ecos_and_libcosim_differ_by_the_recording_step_only(ecos, libcosim):
    n = len(libcosim["step"])
    assert relative_error(libcosim["plant.y"], ecos["plant.y"][:n]) <= REL
    assert relative_error(libcosim["plant.u"][1:], ecos["plant.u"][: n - 1]) <= REL


def test_parallel_jacobi_equals_jacobi(pgnn, ssp, jacobi, tmp_path):
    par = pgnn_simulate(pgnn, ssp, tmp_path / "par.csv", "--stop-time", STOP, "--algorithm", "jacobi", "--parallel")
    for name in LOOP_VARIABLES:
        assert np.array_equal(par[name], jacobi[name]), name
