"""`pgnn train --data` reads the lab's data files: the samples `pgnn identify --plant
Motor8.fmu --ts 1.25e-4` measured at 8 kHz, saved by independent tools (scipy.io.savemat as MAT v5, compressed or not, row or column vectors, double or
single; h5py as a MATLAB v7.3 file: HDF5 after a 512-byte MATLAB header, datasets t, u, y
with MATLAB_class attributes; CSV with other column names, or without a time column and
--ts) give the same model file bit for bit, which `pgnn export` and `pgnn evaluate` run on
Motor8. Bad files are refused with a message naming the
file, the variable and what is wrong."""

import json
import shutil
import subprocess

import h5py
import numpy as np
import pytest
import scipy.io

from cosim_tools import build_motor8

TS = 1.25e-4  # 8 kHz, not a whole number of 1e-4 s samples
TRAIN = ["train", "--kind", "pgnn2", "--neurons", "2", "--restarts", "2", "--seed", "3"]
MATLAB_HEADER = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 HDF5 schema 1.00 ."


def run(pgnn, *args, ok=True):
    p = subprocess.run([str(pgnn), *map(str, args)], capture_output=True, text=True)
    if ok:
        assert p.returncode == 0, p.stderr
    return p


FEEDBACK = ["--mass", "8", "--fb-bandwidth", "20"]


@pytest.fixture(scope="module")
def motor8(tmp_path_factory):
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` (scripts/setup.sh installs gcc)")
    return build_motor8(tmp_path_factory.mktemp("motor8"))


@pytest.fixture(scope="module")
def samples(pgnn, fmus, motor8, tmp_path_factory):
    """t, u, y identified on the test plant Motor8 at 8 kHz (`pgnn identify --plant
    Motor8.fmu --ts 1.25e-4`), as `pgnn identify` wrote them."""
    ident = tmp_path_factory.mktemp("ident") / "ident.csv"
    run(pgnn, "identify", "--plant", motor8, *FEEDBACK, "--ts", TS, "--cycles", "2", "--out", ident)
    data = np.genfromtxt(ident, delimiter=",", names=True)
    return data["time"].copy(), data["u"].copy(), data["y"].copy()


def write_csv(path, header, columns):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for row in zip(*columns):
            f.write(",".join(repr(float(x)) for x in row) + "\n")


def write_v73(path, variables, transpose=False, attributes=True, dtype=None):
    """A MATLAB v7.3 file as MATLAB writes one: a 512-byte userblock with the MAT header text,
    then HDF5; MATLAB stores an n×1 vector as an HDF5 dataset of shape (1, n)."""
    with h5py.File(path, "w", userblock_size=512) as f:
        for name, v in variables.items():
            v = np.asarray(v if dtype is None else v.astype(dtype))
            # A matrix as MATLAB stores it: its dimensions reversed.
            data = v.T if v.ndim == 2 else v.reshape(-1, 1) if transpose else v.reshape(1, -1)
            ds = f.create_dataset(name, data=data, compression="gzip", chunks=True)
            if attributes:
                ds.attrs["MATLAB_class"] = np.bytes_("single" if v.dtype == np.float32 else "double")
    with open(path, "r+b") as f:
        f.write(MATLAB_HEADER.ljust(116) + b"\x00" * 8 + b"\x00\x02IM" + b"\x00" * (512 - 128))


def train(pgnn, data, out, *options):
    run(pgnn, *TRAIN, "--data", data, "--out", out, *options)
    return out.read_bytes()


def test_every_format_gives_the_same_model_bit_for_bit(pgnn, motor8, samples, tmp_path):
    t, u, y = samples
    ref_csv = tmp_path / "ref.csv"
    write_csv(ref_csv, ["time", "u", "y"], [t, u, y])
    reference = train(pgnn, ref_csv, tmp_path / "ref.json")
    assert b'"ts": 0.000125' in reference or b'"ts":0.000125' in reference

    files = {}
    files["v5 column"] = (tmp_path / "col.mat", [])
    scipy.io.savemat(files["v5 column"][0], {"t": t, "u": u, "y": y}, oned_as="column")
    files["v5 compressed row"] = (tmp_path / "row.mat", [])
    scipy.io.savemat(files["v5 compressed row"][0], {"t": t, "u": u, "y": y}, oned_as="row", do_compression=True)
    files["v5 other names"] = (tmp_path / "names.mat", ["--time-column", "zeit", "--input-column", "F", "--output-column", "x"])
    scipy.io.savemat(files["v5 other names"][0], {"zeit": t, "F": u, "x": y, "other": np.eye(3)}, do_compression=True)
    files["v5 without t"] = (tmp_path / "no_t.mat", ["--ts", TS])
    scipy.io.savemat(files["v5 without t"][0], {"u": u, "y": y})
    files["v7.3 column"] = (tmp_path / "v73.mat", [])
    write_v73(files["v7.3 column"][0], {"t": t, "u": u, "y": y})
    files["v7.3 row"] = (tmp_path / "v73row.mat", [])
    write_v73(files["v7.3 row"][0], {"t": t, "u": u, "y": y}, transpose=True)
    files["plain HDF5"] = (tmp_path / "plain.h5", [])
    write_v73(files["plain HDF5"][0], {"t": t, "u": u, "y": y}, attributes=False)
    files["CSV other names"] = (tmp_path / "scope.csv", ["--time-column", "Time [s]", "--input-column", "Force", "--output-column", "Pos"])
    write_csv(files["CSV other names"][0], ["Pos", "Time [s]", "Velocity", "Force"], [y, t, np.zeros_like(t), u])
    files["CSV without time"] = (tmp_path / "no_time.csv", ["--ts", TS])
    write_csv(files["CSV without time"][0], ["u", "y"], [u, y])

    for what, (path, options) in files.items():
        model = train(pgnn, path, tmp_path / f"{path.stem}.json", *options)
        assert model == reference, f"{what}: the model differs from the CSV's"

    # The model trained from the v7.3 file, exported and evaluated on the plant it came from.
    fmu = tmp_path / "Controller.fmu"
    run(pgnn, "export", "--model", tmp_path / "v73.json", *FEEDBACK, "--out", fmu)
    ev = tmp_path / "eval.json"
    run(pgnn, "evaluate", "--plant", motor8, "--controller", fmu, "--trajectory", "nominal", "--json", ev)
    mae = json.loads(ev.read_text())["mae_um"]["nominal"]
    assert 0 < mae < 50, mae

    # Single precision changes the values: the same model as the CSV of the rounded values.
    u32, y32 = u.astype(np.float32), y.astype(np.float32)
    single_csv = tmp_path / "single.csv"
    write_csv(single_csv, ["time", "u", "y"], [t, u32.astype(np.float64), y32.astype(np.float64)])
    single = train(pgnn, single_csv, tmp_path / "single.json")
    assert single != reference
    v5 = tmp_path / "single.mat"
    scipy.io.savemat(v5, {"t": t.astype(np.float32), "u": u32, "y": y32}, do_compression=True)
    v73 = tmp_path / "single73.mat"
    write_v73(v73, {"t": t, "u": u, "y": y}, dtype=np.float32)
    for what, path in [("v5 single", v5), ("v7.3 single", v73)]:
        model = train(pgnn, path, tmp_path / f"{path.stem}.json")
        assert model == single, f"{what}: the model differs from the single-rounded CSV's"


def refused(pgnn, path, *options):
    p = run(pgnn, *TRAIN, "--data", path, "--out", path.with_suffix(".json"), *options, ok=False)
    assert p.returncode != 0 and "panicked" not in p.stderr, p.stderr
    assert not path.with_suffix(".json").exists()
    assert str(path) in p.stderr, p.stderr
    return p.stderr


def test_bad_mat_files_are_refused_with_the_variable(pgnn, samples, tmp_path):
    t, u, y = samples
    n = 2000
    t, u, y = t[:n], u[:n], y[:n]
    cases = [
        ("complex", {"t": t, "u": u + 1j, "y": y}, "variable `u`: is complex"),
        ("int", {"t": t, "u": u, "y": (y * 1e9).astype(np.int32)}, "variable `y`: is int32"),
        ("sparse", {"t": t, "u": scipy.sparse.csc_matrix(u.reshape(-1, 1)), "y": y}, "variable `u`: is sparse"),
        ("struct", {"IOData": {"t": t, "u": u, "y": y}}, "`IOData` is a struct"),
        ("matrix", {"t": t, "u": np.vstack([u, u]), "y": y}, "variable `u`: is a 2×2000 array, not a vector"),
        ("missing", {"t": t, "u": u}, "no variable `y` (the file holds t, u;"),
        ("short", {"t": t, "u": u, "y": y[:-1]}, "the variables differ in length: `t` 2000, `u` 2000, `y` 1999"),
        ("nan", {"t": t, "u": np.where(np.arange(n) == 99, np.nan, u), "y": y},
         "variable `u`, element 100: NaN is not a finite number"),
        ("mm", {"t": t, "u": u, "y": np.where(np.arange(n) == 10, 50.0, y)},
         "variable `y`, element 11: 50 is beyond ±10 m; positions are read in metres"),
        ("gap", {"t": np.where(np.arange(n) >= 500, t + TS, t), "u": u, "y": y},
         "the time column is not uniformly sampled: element 501 steps 0.00025 s after element 500"),
    ]
    for name, variables, expected in cases:
        path = tmp_path / f"{name}.mat"
        scipy.io.savemat(path, variables, do_compression=name != "int")
        err = refused(pgnn, path)
        assert expected in err, f"{name}: {err}"
    path = tmp_path / "both.mat"
    scipy.io.savemat(path, {"t": t, "u": u, "y": y})
    assert "both a time variable `t` and --ts were given" in refused(pgnn, path, "--ts", TS)
    path = tmp_path / "v4.mat"
    scipy.io.savemat(path, {"t": t, "u": u, "y": y}, format="4")
    assert "not a MAT file this reader knows" in refused(pgnn, path)


def test_bad_v73_files_are_refused_with_the_variable(pgnn, samples, tmp_path):
    t, u, y = samples
    n = 2000
    t, u, y = t[:n], u[:n], y[:n]
    path = tmp_path / "missing.mat"
    write_v73(path, {"t": t, "u": u})
    assert "no variable `y` (the file holds t, u;" in refused(pgnn, path)
    path = tmp_path / "int.mat"
    write_v73(path, {"t": t, "u": u, "y": y})
    with h5py.File(path, "r+") as f:
        del f["y"]
        f.create_dataset("y", data=np.arange(n, dtype=np.int64).reshape(1, -1)).attrs["MATLAB_class"] = np.bytes_("int64")
    assert "variable `y` is int64" in refused(pgnn, path)
    path = tmp_path / "complex.mat"
    write_v73(path, {"t": t, "u": u, "y": y})
    with h5py.File(path, "r+") as f:
        del f["u"]
        f.create_dataset("u", data=(u + 1j).reshape(1, -1))
    assert "variable `u` is complex" in refused(pgnn, path)
    path = tmp_path / "struct.mat"
    write_v73(path, {})
    with h5py.File(path, "r+") as f:
        g = f.create_group("IOData")
        g.attrs["MATLAB_class"] = np.bytes_("struct")
        for name, v in {"t": t, "u": u, "y": y}.items():
            g.create_dataset(name, data=v.reshape(1, -1))
    assert "no variable `t` (the file holds IOData;" in (err := refused(pgnn, path))
    assert "`IOData` is a struct: MATLAB's save(FILE, '-struct', 'IOData', '-v7.3')" in err
    path = tmp_path / "nan.mat"
    write_v73(path, {"t": t, "u": u, "y": np.where(np.arange(n) == 7, np.inf, y)})
    assert "variable `y`, element 8: inf is not a finite number" in refused(pgnn, path)
    path = tmp_path / "matrix.mat"
    write_v73(path, {"t": t, "u": np.vstack([u, u]), "y": y})
    assert "variable `u` is a 2×2000 array, not a vector" in refused(pgnn, path)
