#!/usr/bin/env bash
# All tests: installs what they need, then the Rust workspace tests (release build:
# the convergence and closed-loop tests integrate millions of samples) and the
# Python tests that check the FMUs in independent FMI tools.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The tree's form: formatted, and clippy-clean with warnings as errors.
cargo fmt --all --check
cargo clippy --workspace --all-targets --release -- -D warnings
# The API documentation builds without a warning (broken intra-doc links and the like).
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps
cargo test --workspace --release
# Benchmarks are not tests: only that they build (scripts/bench.sh times them).
cargo test --workspace --release --benches --no-run
if compgen -G "tests/test_*.py" >/dev/null; then
    # Every platform, so that tests/test_platforms.py runs the win64 DLLs under Wine and
    # the aarch64 libraries under qemu-user.
    cargo xtask fmu --platforms linux64,win64,aarch64
    cargo build --release -p pgnn-master
    .venv/bin/python -m pytest -q tests
fi
