#!/usr/bin/env bash
# The benchmarks in one run, printed as one table of figures beside their
# targets (tests/bench_table.py). Timing only: never part of scripts/test.sh, which
# only checks that the benches build. Options: --reproduce (also time `pgnn reproduce`,
# minutes), --cycles N, --repeats N.
set -euo pipefail
cd "$(dirname "$0")/.."
for f in target/release/pgnn target/fmu/ClmLoop.ssp; do
    [[ -e $f ]] || { echo "missing $f: run cargo xtask fmu && cargo build --release -p pgnn-master" >&2; exit 1; }
done
exec .venv/bin/python tests/bench_table.py "$@"
