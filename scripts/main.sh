#!/usr/bin/env bash
# The main job: installs what it needs, builds, and runs the study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo xtask fmu
cargo build --release -p pgnn-master
# The paper's study through the FMUs, with the recommended method for the motions off the
# training motion beside it (the x rows, docs/extrapolation.md). Default: the quick run (5
# restarts per network configuration, a few minutes on 2 cores); `bash scripts/main.sh
# --restarts 50 --extrapolation` is the paper's M = 50. Results in out/reproduce/.
if [ $# -eq 0 ]; then set -- --quick --extrapolation; fi
./target/release/pgnn reproduce "$@"
