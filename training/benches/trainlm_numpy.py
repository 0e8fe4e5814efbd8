"""The numpy baseline of the training benchmark: one MATLAB-trainlm epoch, vectorized.

The same network and parameter layout as `pgnn-network` (`W1` row-major n x d, `b1`,
`W2`, `Wp` for PGNN-II, `b2`; tanh hidden layer; normalized inputs and output) and the
same epoch as `pgnn-training`'s solver: the explicit Jacobian `J` (N x P) by numpy
broadcasting, `J'J`, `J'r` and `r'r`, one trial step `(J'J + mu I) dp = -J'r`, the trial
sum of squares, and the validation sum of squares at the trial weights.

Run by `cargo bench -p pgnn-training --bench training`, which writes the normalized data,
the initial weights and its own results to a directory (raw little-endian f64 files and
`meta.txt`); this script checks that its results equal the Rust ones and times the
epoch. Also imported by `tests/test_trainlm_numpy.py`.
"""

import sys
import time
from pathlib import Path

import numpy as np


def unpack(p, d, n, linear):
    """The weights of the flat vector `p`: W1 (n x d), b1, W2, Wp (or None), b2."""
    k = n * d
    w1 = p[:k].reshape(n, d)
    b1 = p[k : k + n]
    w2 = p[k + n : k + 2 * n]
    wp = p[k + 2 * n : k + 2 * n + d] if linear else None
    return w1, b1, w2, wp, p[-1]


def num_params(d, n, linear):
    """Length of the parameter vector."""
    return n * d + 2 * n + (d if linear else 0) + 1


def forward(p, x, d, n, linear):
    """Normalized outputs at normalized inputs `x` (N x d), and the hidden outputs H."""
    w1, b1, w2, wp, b2 = unpack(p, d, n, linear)
    h = np.tanh(x @ w1.T + b1)
    out = h @ w2 + b2
    if linear:
        out += x @ wp
    return out, h


def residuals(p, x, y, d, n, linear):
    """`out - y`."""
    return forward(p, x, d, n, linear)[0] - y


def sum_of_squares(p, x, y, d, n, linear):
    """`r'r`."""
    r = residuals(p, x, y, d, n, linear)
    return float(r @ r)


def jacobian(p, x, y, d, n, linear):
    """The Jacobian `dr/dp` (N x P, columns in layout order) and the residuals."""
    w1, b1, w2, wp, b2 = unpack(p, d, n, linear)
    out, h = forward(p, x, d, n, linear)
    a = w2 * (1.0 - h * h)  # d out / d b1, N x n
    m = x.shape[0]
    jac = np.empty((m, num_params(d, n, linear)))
    k = n * d
    jac[:, :k] = (a[:, :, None] * x[:, None, :]).reshape(m, k)  # d out / d W1[j, i]
    jac[:, k : k + n] = a
    jac[:, k + n : k + 2 * n] = h
    if linear:
        jac[:, k + 2 * n : k + 2 * n + d] = x
    jac[:, -1] = 1.0
    return jac, out - y


def normal_equations(p, x, y, d, n, linear):
    """`J'J`, `J'r`, `r'r`."""
    jac, r = jacobian(p, x, y, d, n, linear)
    return jac.T @ jac, jac.T @ r, float(r @ r)


def trial_step(jtj, jtr, mu):
    """`dp = -(J'J + mu I)^-1 J'r`."""
    return np.linalg.solve(jtj + mu * np.eye(jtj.shape[0]), -jtr)


def epoch(p, train, validation, d, n, linear, mu):
    """One trainlm epoch: normal equations, one trial step and its sum of squares, the
    validation sum of squares at the trial weights."""
    jtj, jtr, sse = normal_equations(p, *train, d, n, linear)
    trial = p + trial_step(jtj, jtr, mu)
    trial_sse = sum_of_squares(trial, *train, d, n, linear)
    val_sse = sum_of_squares(trial, *validation, d, n, linear)
    return {"jtj": jtj, "jtr": jtr, "sse": sse, "trial_sse": trial_sse, "val_sse": val_sse}


def max_relative_difference(a, b):
    """Largest |a - b| relative to the largest |b| (norm-wise, as for a matrix)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), np.finfo(float).tiny))


def blas_name():
    """Which BLAS numpy calls."""
    try:
        from threadpoolctl import threadpool_info

        libs = [f"{i['internal_api']} {i.get('version')} ({i.get('architecture')}, {i['num_threads']} threads)" for i in threadpool_info() if i["user_api"] == "blas"]
        if libs:
            return ", ".join(libs)
    except ImportError:
        pass
    try:
        blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
        return f"{blas.get('name')} {blas.get('version')} ({blas.get('openblas configuration', '')})".strip()
    except Exception:  # noqa: BLE001 - older numpy: no dict mode
        return "unknown"


def load(directory):
    """The benchmark's data, initial weights and Rust results."""
    directory = Path(directory)
    meta = dict(line.split(maxsplit=1) for line in (directory / "meta.txt").read_text().splitlines() if line.strip())
    d, n, linear = int(meta["d"]), int(meta["n"]), meta["linear"] == "1"
    f64 = lambda name: np.fromfile(directory / name, dtype="<f8")  # noqa: E731
    # Columns are stored one after the other (d x N); the network wants rows (N x d).
    x_train = np.ascontiguousarray(f64("x_train.f64").reshape(d, -1).T)
    x_val = np.ascontiguousarray(f64("x_val.f64").reshape(d, -1).T)
    p = f64("p0.f64")
    np_ = num_params(d, n, linear)
    rust = {
        "jtj": f64("jtj.f64").reshape(np_, np_),
        "jtr": f64("jtr.f64"),
        "sse": float(meta["sse"]),
        "trial_sse": float(meta["trial_sse"]),
        "val_sse": float(meta["val_sse"]),
    }
    return {
        "d": d,
        "n": n,
        "linear": linear,
        "mu": float(meta["mu"]),
        "repeats": int(meta["repeats"]),
        "train": (x_train, f64("y_train.f64")),
        "validation": (x_val, f64("y_val.f64")),
        "p": p,
        "rust": rust,
    }


def main(directory):
    b = load(directory)
    d, n, linear, mu = b["d"], b["n"], b["linear"], b["mu"]
    print(f"numpy {np.__version__}, BLAS: {blas_name()}")
    result = epoch(b["p"], b["train"], b["validation"], d, n, linear, mu)
    ok = True
    for key in ["jtj", "jtr", "sse", "trial_sse", "val_sse"]:
        diff = max_relative_difference(result[key], b["rust"][key])
        good = diff <= 1e-9
        ok &= good
        print(f"check {key} max_rel_diff {diff:.2e} {'ok' if good else 'MISMATCH'}")
    best = float("inf")
    for _ in range(b["repeats"]):
        t0 = time.perf_counter()
        epoch(b["p"], b["train"], b["validation"], d, n, linear, mu)
        best = min(best, time.perf_counter() - t0)
    print(f"numpy_epoch_ms {best * 1e3:.4f}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
