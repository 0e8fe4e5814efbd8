//! Seeded initial weights. Hidden layer: Nguyen-Widrow (MATLAB's `initnw`), which
//! spreads the neurons' active regions over the normalized input range [-1, 1]; output
//! layer uniform in [-0.5, 0.5]. PGNN-II's physics layer starts at the friction
//! compensator (docs/paper.md §4), expressed in normalized units.

use pgnn_network::Network;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The generator of restart `restart` of a training seeded with `seed`: independent
/// streams, so restarts can run in any order on any number of threads.
pub fn rng(seed: u64, restart: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(restart);
    rng
}

/// Initial weights for `net`'s layout. `physics` gives PGNN-II's physics layer in
/// physical units (e.g. the friction compensator's `[m, -1, 0, 0, fv, fv, fc, fc]`).
pub fn initial_weights(net: &Network, physics: Option<&[f64]>, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let l = net.layout();
    let mut p = vec![0.0; l.len()];
    let beta = 0.7 * (l.hidden as f64).powf(1.0 / l.inputs as f64);
    for j in 0..l.hidden {
        let row: Vec<f64> = (0..l.inputs).map(|_| rng.random_range(-1.0..1.0)).collect();
        let norm = row.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
        for (i, w) in row.iter().enumerate() {
            p[l.w1(j, i)] = beta * w / norm;
        }
        p[l.b1(j)] = rng.random_range(-beta..beta);
        p[l.w2(j)] = rng.random_range(-0.5..0.5);
    }
    p[l.b2()] = rng.random_range(-0.5..0.5);
    if l.linear
        && let Some(w) = physics
    {
        let (wn, bias) = net.normalized_linear(w);
        for (i, x) in wn.iter().enumerate() {
            p[l.wp(i)] = *x;
        }
        p[l.b2()] = bias;
    }
    p
}
