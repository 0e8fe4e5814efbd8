"""Encoder quantization and position noise (docs/measurement.md): the zero-phase prefilter of
`pgnn train` is scipy's sosfiltfilt; `pgnn identify --quantization --position-noise` gives whole
counts, and the same data bit for bit in process and through the FMUs (a sensor between the plant
FMU and the controller FMU); the model file records the prefilter; bad options are refused."""

import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

ROOT = Path(__file__).resolve().parent.parent
FILTFILT = ROOT / "target" / "release" / "examples" / "filtfilt"


@pytest.fixture(scope="module")
def filtfilt():
    if not FILTFILT.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "pgnn-training", "--example", "filtfilt"], cwd=ROOT, check=True)
    return FILTFILT


def rust_filtfilt(exe, x, order, cutoff, ts):
    text = "\n".join(repr(float(v)) for v in x) + "\n"
    out = subprocess.run([str(exe), str(order), str(cutoff), str(ts)], input=text, capture_output=True, text=True, check=True)
    return np.array([float(v) for v in out.stdout.split()])


@pytest.mark.parametrize("order,cutoff,ts", [(4, 1000.0, 1e-4), (2, 100.0, 1e-4), (4, 300.0, 1.25e-4), (6, 50.0, 2.5e-4)])
def test_the_prefilter_is_scipys_sosfiltfilt(filtfilt, order, cutoff, ts):
    rng = np.random.default_rng(order)
    t = np.arange(20_000) * ts
    # A quantized, noisy motion and a dithered force: what the prefilter sees.
    x = np.round((0.05 * np.sin(2 * np.pi * 2 * t) + 1e-8 * rng.standard_normal(t.size)) / 1e-8) * 1e-8
    u = np.repeat(80 * rng.standard_normal(t.size // 100 + 1), 100)[: t.size]
    sos = signal.butter(order, cutoff, fs=1 / ts, output="sos")
    for v in (x, u):
        ours = rust_filtfilt(filtfilt, v, order, cutoff, ts)
        theirs = signal.sosfiltfilt(sos, v)
        assert np.max(np.abs(ours - theirs)) <= 1e-10 * np.max(np.abs(v))


def columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


Q, S = 1e-8, 3e-9


@pytest.fixture(scope="module")
def measured(pgnn, fmus, tmp_path_factory):
    plant, controller = fmus
    d = tmp_path_factory.mktemp("measurement")
    opts = ["--cycles", "1", "--seed", "4", "--quantization", str(Q), "--position-noise", str(S), "--noise-seed", "2"]
    inproc, cosim = d / "in-process.csv", d / "fmus.csv"
    subprocess.run([str(pgnn), "identify", *opts, "--out", inproc], check=True)
    subprocess.run([str(pgnn), "identify", "--plant", plant, "--controller", controller, *opts, "--out", cosim], check=True)
    clean = d / "clean.csv"
    subprocess.run([str(pgnn), "identify", "--cycles", "1", "--seed", "4", "--out", clean], check=True)
    return d, inproc, cosim, clean


def test_the_measured_data_are_whole_counts_and_the_same_through_the_fmus(measured):
    _, inproc, cosim, clean = measured
    head_a, a = columns(inproc)
    head_b, b = columns(cosim)
    assert head_a == ["time", "u", "y"] and head_b == ["time", "u", "y", "r"]
    assert len(a) == len(b) == 39_340
    # time, u and y, bit for bit (the same text).
    assert [r[:3] for r in a] == [r[:3] for r in b]
    y = np.array([float(r[2]) for r in a])
    assert np.all(np.round(y / Q) * Q == y)
    # Noise and counts changed the data (and the loop): not the exact run.
    _, c = columns(clean)
    yc = np.array([float(r[2]) for r in c])
    assert 0 < np.max(np.abs(y - yc)) < 1e-6


def train(pgnn, data, out, *extra):
    subprocess.run([str(pgnn), "train", "--kind", "pgnn2", "--restarts", "1", "--data", data, "--out", out, *extra], check=True, capture_output=True)
    return json.loads(Path(out).read_text())["training"]


def test_the_model_file_records_the_prefilter(pgnn, measured):
    d, inproc, _, clean = measured
    auto = train(pgnn, inproc, d / "auto.json")
    p = auto["prefilter"]
    assert (p["cutoff_hz"], p["order"]) == (1000.0, 4) and p["rule"].startswith("auto: estimated position noise")
    assert "u and y" in p["method"]
    # Exact data: auto leaves them as they are and the file has no prefilter.
    assert "prefilter" not in train(pgnn, clean, d / "clean.json")
    assert "prefilter" not in train(pgnn, inproc, d / "none.json", "--prefilter", "none")
    set_ = train(pgnn, clean, d / "set.json", "--prefilter", "500")
    assert (set_["prefilter"]["cutoff_hz"], set_["prefilter"]["rule"]) == (500.0, "set (--prefilter)")
    # The data hash is the file's, not the filtered data's.
    assert set_["data_hash"] == train(pgnn, clean, d / "clean2.json", "--prefilter", "none")["data_hash"]


@pytest.mark.parametrize(
    "option,value,expected",
    [
        ("--quantization", "-1e-9", "not a finite number of metres >= 0"),
        ("--quantization", "NaN", "not a finite number of metres >= 0"),
        ("--position-noise", "inf", "not a finite number of metres >= 0"),
        ("--position-noise", "1nm", "invalid float literal"),
    ],
)
def test_identify_refuses_bad_measurements(pgnn, tmp_path, option, value, expected):
    r = subprocess.run([str(pgnn), "identify", "--cycles", "1", f"{option}={value}", "--out", tmp_path / "x.csv"], capture_output=True, text=True)
    assert r.returncode != 0 and expected in r.stderr, r.stderr
    assert not (tmp_path / "x.csv").exists()


@pytest.mark.parametrize(
    "value,expected",
    [
        ("0", "expected auto, none, or a cutoff in Hz"),
        ("-5", "expected auto, none, or a cutoff in Hz"),
        ("fast", "expected auto, none, or a cutoff in Hz"),
        ("6000", "below the Nyquist frequency 5000 Hz"),
    ],
)
def test_train_refuses_bad_prefilters(pgnn, measured, value, expected):
    d, _, _, clean = measured
    r = subprocess.run([str(pgnn), "train", "--kind", "pgnn2", "--restarts", "1", "--data", clean, "--out", d / "bad.json", f"--prefilter={value}"], capture_output=True, text=True)
    assert r.returncode != 0 and expected in r.stderr, r.stderr
