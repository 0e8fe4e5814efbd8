#!/usr/bin/env bash
# The feedback-bandwidth sweep of docs/batch.md: the controller FMU's feedback bandwidth
# (its gain set to m (2 pi fb)^2 / 3 for the nominal 19.96 kg, so the crossover is at fb)
# against the plant's force-ripple amplitude, for the feedforward kinds none, mass and
# friction (75 co-simulations of ClmLoop.ssp on the nominal motion), reduced to the
# tracking error's MAE and largest |e| while they run, and the MAE drawn as a heat map.
# Needs `cargo xtask fmu` and `cargo build --release -p pgnn-master`.
# For a cluster: `batch slurm --partition P --sets-per-task 8` in place of `batch run`.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/bandwidth_ripple}
./target/release/pgnn batch run target/fmu/ClmLoop.ssp --sets examples/bandwidth_ripple_sets.csv \
    --out-dir "$out" --no-traces --summary controller.e:mae,maxabs,rms
./target/release/pgnn batch plot "$out/summary.csv" --x controller.fb_bandwidth \
    --y plant.ripple_a1 --value controller.e:mae --facet controller.feedforward \
    --value-scale 1e6 --value-label "MAE [um]" --log-color --out "$out/heatmap.png"
