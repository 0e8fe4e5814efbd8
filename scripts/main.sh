#!/usr/bin/env bash
# The main job: installs what it needs, builds, and runs the study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo xtask fmu
cargo build --release -p pgnn-master
# The paper's study through the FMUs. Default: the quick run (5 restarts per network
# configuration, a few minutes on 2 cores); `bash scripts/main.sh --restarts 50` is the
# paper's M = 50. Results in out/reproduce/.
if [ $# -eq 0 ]; then set -- --quick; fi
./target/release/pgnn reproduce "$@"
