#!/usr/bin/env bash
# The main job: installs what it needs, builds, and runs the study.
#
#   bash scripts/main.sh [--platforms all | LIST] [pgnn reproduce options]
#
# By default the FMUs are built for this machine only (`cargo xtask fmu --platforms native`:
# one release build shared with the pgnn binary, no cross toolchain); `--platforms all`
# builds the archives to hand on (linux64 against glibc 2.28, win64, aarch64) and installs
# the cross toolchains for them.
set -euo pipefail
cd "$(dirname "$0")/.."
platforms=native
if [ "${1:-}" = --platforms ]; then
    platforms=${2:?--platforms takes all, native or a list such as linux64,win64}
    [ "$platforms" != all ] || platforms=linux64,win64,aarch64
    shift 2
fi
if [ "$platforms" = native ]; then
    bash scripts/setup.sh --main
else
    bash scripts/setup.sh --cross
fi
cargo build --release -p pgnn-master
cargo xtask fmu --platforms "$platforms"
# The paper's study through the FMUs, with the recommended method for the motions off the
# training motion beside it (the x rows, docs/extrapolation.md). Default: the quick run (5
# restarts per network configuration, a few minutes on 2 cores); `bash scripts/main.sh
# --restarts 50 --extrapolation` is the paper's M = 50. Results in out/reproduce/.
if [ $# -eq 0 ]; then set -- --quick --extrapolation; fi
./target/release/pgnn reproduce "$@"
