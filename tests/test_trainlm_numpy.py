"""The numpy baseline of the training benchmark (training/benches/trainlm_numpy.py) is
itself right: its Jacobian, J'J and J'r equal finite differences of its residuals, and
its trial step is the Levenberg-Marquardt step."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "training" / "benches" / "trainlm_numpy.py"


def load_module():
    spec = importlib.util.spec_from_file_location("trainlm_numpy", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


lm = load_module()


def problem(linear, seed=0, d=3, n=2, m=40):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1.0, 1.0, size=(m, d))
    y = rng.uniform(-1.0, 1.0, size=m)
    p = rng.uniform(-1.0, 1.0, size=lm.num_params(d, n, linear))
    return p, x, y, d, n, linear


def finite_difference_jacobian(p, x, y, d, n, linear, h=1e-6):
    cols = []
    for k in range(p.size):
        e = np.zeros_like(p)
        e[k] = h
        cols.append((lm.residuals(p + e, x, y, d, n, linear) - lm.residuals(p - e, x, y, d, n, linear)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.mark.parametrize("linear", [True, False])
def test_jacobian_and_normal_equations_equal_finite_differences(linear):
    p, x, y, d, n, linear = problem(linear)
    jac, r = lm.jacobian(p, x, y, d, n, linear)
    fd = finite_difference_jacobian(p, x, y, d, n, linear)
    assert jac.shape == (x.shape[0], lm.num_params(d, n, linear))
    np.testing.assert_allclose(jac, fd, rtol=1e-7, atol=1e-8)
    jtj, jtr, sse = lm.normal_equations(p, x, y, d, n, linear)
    np.testing.assert_allclose(jtj, fd.T @ fd, rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(jtr, fd.T @ r, rtol=1e-7, atol=1e-7)
    assert sse == pytest.approx(float(r @ r), rel=1e-14)
    # J'r is half the gradient of the sum of squares.
    h = 1e-6
    grad = [
        (lm.sum_of_squares(p + h * e, x, y, d, n, linear) - lm.sum_of_squares(p - h * e, x, y, d, n, linear)) / (2 * h)
        for e in np.eye(p.size)
    ]
    np.testing.assert_allclose(jtr, 0.5 * np.array(grad), rtol=1e-6, atol=1e-7)


def test_layout_matches_the_rust_network():
    # W1 row-major n x d, b1, W2, Wp, b2: one neuron on, the output is w2 tanh(w1 x + b1) + wp x + b2.
    d, n = 2, 2
    p = np.array([0.3, -0.2, 0.0, 0.0, 0.1, 0.0, 0.5, 0.0, 0.7, -0.4, 0.25])
    x = np.array([[0.6, -0.8]])
    out, _ = lm.forward(p, x, d, n, True)
    expected = 0.5 * np.tanh(0.3 * 0.6 - 0.2 * -0.8 + 0.1) + 0.7 * 0.6 - 0.4 * -0.8 + 0.25
    assert out[0] == pytest.approx(expected, rel=1e-15)


def test_epoch_takes_the_levenberg_marquardt_step():
    p, x, y, d, n, linear = problem(True, seed=1, m=200)
    validation = (x[:50], y[:50])
    mu = 1e-3
    result = lm.epoch(p, (x, y), validation, d, n, linear, mu)
    jac, r = lm.jacobian(p, x, y, d, n, linear)
    dp = np.linalg.lstsq(np.vstack([jac, np.sqrt(mu) * np.eye(p.size)]), -np.concatenate([r, np.zeros(p.size)]), rcond=None)[0]
    np.testing.assert_allclose(lm.trial_step(result["jtj"], result["jtr"], mu), dp, rtol=1e-6, atol=1e-9)
    assert result["trial_sse"] == pytest.approx(lm.sum_of_squares(p + dp, x, y, d, n, linear), rel=1e-9)
    assert result["val_sse"] == pytest.approx(lm.sum_of_squares(p + dp, *validation, d, n, linear), rel=1e-9)
    assert result["trial_sse"] < result["sse"]
