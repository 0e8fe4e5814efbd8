#!/usr/bin/env bash
# The main job: installs what it needs, builds, and runs the study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release -p pgnn-master
./target/release/pgnn baseline "$@"
