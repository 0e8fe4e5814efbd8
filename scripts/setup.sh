#!/usr/bin/env bash
# Installs what the project needs on a fresh Debian machine that has the Rust toolchain
# and Python 3, for one of three purposes:
#
#   bash scripts/setup.sh --main    the main job (scripts/main.sh): a C compiler for the
#                                   linker and the figures' font; nothing else
#   bash scripts/setup.sh --cross   the main job with FMUs for every platform
#                                   (scripts/main.sh --platforms all): also the cross
#                                   toolchains and .venv with cargo-zigbuild and ziglang
#   bash scripts/setup.sh           all tests (scripts/test.sh): also Wine, qemu-user,
#                                   valgrind, Slurm and munge, rustfmt and clippy, .venv
#                                   with the test tools of tests/requirements.txt, and the
#                                   Python package pgnn_fmu built from this checkout into it
#   bash scripts/setup.sh --tests --no-package
#                                   the same without the package, and
#   bash scripts/setup.sh --python-package
#                                   the package alone (scripts/test.sh builds it after the
#                                   Rust tests, which compile most of what it is built from)
#
# Debian packages are installed only when what they provide is missing, so a second run
# installs nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
purpose=${1:---tests}
package=yes
[ "${2:-}" != --no-package ] || package=no
case "$purpose" in
    --main | --cross | --tests) ;;
    --python-package) ;;
    *) echo "usage: bash scripts/setup.sh [--main | --cross | --tests [--no-package] | --python-package]" >&2; exit 2 ;;
esac

# The Python package pgnn_fmu (python/: PyO3 and maturin, an abi3 wheel) built from this
# checkout and installed into .venv, which the test tools' installation made; built again
# only when a source it is built from changed (the stamp hashes the workspace's Rust
# sources and manifests and python/).
python_package() {
    local stamp=.venv/.pgnn_fmu.sha want
    want=$(find . \( -path ./target -o -path ./.venv -o -path ./out -o -path ./fuzzing/fuzz \
            -o -name __pycache__ \) -prune -o -type f \( -name '*.rs' -o -name Cargo.toml \
            -o -name Cargo.lock -o -path './python/*' \) -print \
        | LC_ALL=C sort | xargs sha256sum | sha256sum | cut -d' ' -f1)
    if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ] || ! .venv/bin/python -c 'import pgnn_fmu' 2>/dev/null; then
        echo "setup: building and installing the Python package pgnn_fmu (python/)"
        # maturin comes from tests/requirements.txt (its build hook runs the maturin command,
        # hence the PATH), so the build needs no isolated environment.
        PATH="$PWD/.venv/bin:$PATH" .venv/bin/python -m pip install -q --no-build-isolation ./python
        echo "$want" > "$stamp"
    fi
}
if [ "$purpose" = --python-package ]; then
    [ -x .venv/bin/python ] || { echo "setup: run bash scripts/setup.sh --tests first" >&2; exit 2; }
    python_package
    exit 0
fi

# The main job's Debian packages.
need=()
command -v cc >/dev/null || need+=(gcc)
[ -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need+=(fonts-dejavu-core)
# The FMU binaries for other platforms (xtask's cross-build, tests/test_platforms.py):
# MinGW-w64 builds win64 and the aarch64 cross compiler and C library build the aarch64
# test harness; objdump reads the glibc symbol versions. Installed without recommends.
cross=()
venv=no
if [ "$purpose" != --main ]; then
    venv=yes
    if ! python3 -c 'import ensurepip, venv' 2>/dev/null; then need+=(python3-venv); fi
    command -v x86_64-w64-mingw32-gcc >/dev/null || cross+=(mingw-w64)
    command -v aarch64-linux-gnu-gcc >/dev/null || cross+=(gcc-aarch64-linux-gnu)
    [ -e /usr/aarch64-linux-gnu/lib/libc.so.6 ] || cross+=(libc6-dev-arm64-cross)
    command -v objdump >/dev/null || cross+=(binutils)
fi
# What only the tests use: Wine runs the win64 binaries and qemu-user the aarch64 ones
# (Wine's recommends pull in a desktop's worth of fonts and media libraries, so none);
# valgrind checks the FMUs' memory; libcosimpy's native library links oneTBB; a single-node
# Slurm cluster for tests/test_slurm.py (the test starts munged, slurmctld and slurmd
# itself, as its own processes; the packages' services are not started, see below).
slurm=()
if [ "$purpose" = --tests ]; then
    command -v valgrind >/dev/null || need+=(valgrind)
    { ldconfig -p 2>/dev/null || /sbin/ldconfig -p 2>/dev/null; } | grep -q 'libtbb\.so\.12' || need+=(libtbb12)
    [ -x /usr/lib/wine/wine64 ] || command -v wine64 >/dev/null || cross+=(wine64 wine)
    command -v qemu-aarch64 >/dev/null || cross+=(qemu-user)
    command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null || slurm+=(slurm-wlm)
    command -v munged >/dev/null || slurm+=(munge)
fi
if [ ${#need[@]} -gt 0 ] || [ ${#cross[@]} -gt 0 ] || [ ${#slurm[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get update -qq
    if [ ${#need[@]} -gt 0 ]; then
        echo "setup: installing Debian packages: ${need[*]}"
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
    fi
    if [ ${#cross[@]} -gt 0 ]; then
        echo "setup: installing Debian packages: ${cross[*]}"
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
            "${cross[@]}" >/dev/null
    fi
    if [ ${#slurm[@]} -gt 0 ]; then
        echo "setup: installing Debian packages: ${slurm[*]} (their services not started)"
        # policy-rc.d 101 keeps the packages' scripts from starting munge and Slurm daemons
        # of the system's: the test runs its own.
        policy=""
        if [ ! -e /usr/sbin/policy-rc.d ]; then
            policy=/usr/sbin/policy-rc.d
            printf '#!/bin/sh\nexit 101\n' | $SUDO tee "$policy" >/dev/null
            $SUDO chmod +x "$policy"
        fi
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
            "${slurm[@]}" >/dev/null
        [ -z "$policy" ] || $SUDO rm -f "$policy"
    fi
fi

if command -v rustup >/dev/null; then
    # rustfmt and clippy for the form checks of scripts/test.sh (rustup's default profile
    # has them; a minimal profile does not).
    if [ "$purpose" = --tests ]; then
        for c in rustfmt clippy; do
            rustup component list --installed 2>/dev/null | grep -q "^$c" || rustup component add "$c"
        done
    fi
    # The Rust standard libraries of the cross-built platforms (win64, aarch64).
    if [ "$purpose" != --main ]; then
        for t in x86_64-pc-windows-gnu aarch64-unknown-linux-gnu; do
            rustup target list --installed 2>/dev/null | grep -qx "$t" || rustup target add "$t"
        done
    fi
fi

[ "$venv" = yes ] || exit 0
# Python virtual environment: cargo-zigbuild with ziglang (the linux64 and aarch64 binaries
# linked against glibc 2.28) and, for the tests, fmpy and the other test tools.
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
if [ "$purpose" = --cross ]; then
    grep -E '^(cargo-zigbuild|ziglang)==' tests/requirements.txt > .venv/cross-requirements.txt
    .venv/bin/python -m pip install -q -r .venv/cross-requirements.txt
    exit 0
fi
stamp=.venv/.requirements.sha
want=$(sha256sum tests/requirements.txt | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    .venv/bin/python -m pip install -q --upgrade pip
    .venv/bin/python -m pip install -q -r tests/requirements.txt
    echo "$want" > "$stamp"
fi
# ecospy's wheel ships the `ecos` command without its run bit.
.venv/bin/python - <<'PY'
import importlib.util, os, stat
from pathlib import Path
spec = importlib.util.find_spec("ecospy")  # locates the package without loading it
if spec and spec.origin:
    exe = Path(spec.origin).parent / "binaries" / "ecos"
    if exe.exists() and not os.access(exe, os.X_OK):
        exe.chmod(exe.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
PY
[ "$package" = no ] || python_package
