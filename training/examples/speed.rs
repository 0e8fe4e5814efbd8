use pgnn_network::{Activation, Kind, Network};
use pgnn_physics::identification::*;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_training::dataset::Dataset;
use pgnn_training::kernel;
fn main() {
    let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    for (kind, act, n) in [
        (Kind::Pgnn2, Activation::Tanh, 2),
        (Kind::Pgnn2, Activation::Relu, 4),
        (Kind::Nnarx, Activation::Tanh, 2),
    ] {
        let ds = Dataset::from_io(&data, kind.feature_map(), split.train.clone());
        let (i, o) = ds.ranges();
        let norm = ds.normalized(&i, &o);
        let l = kind.layout(n);
        let net = Network {
            kind,
            activation: act,
            hidden: n,
            input_norm: i,
            output_norm: o,
            ts: TS,
            params: (0..l.len()).map(|k| (k as f64 * 0.37).sin()).collect(),
        };
        let reps = 20;
        let t0 = std::time::Instant::now();
        let mut s = 0.0;
        for _ in 0..reps {
            s += kernel::normal_equations(&net, &net.params, &norm.columns, &norm.target).sse;
        }
        let ne = t0.elapsed().as_secs_f64() / reps as f64;
        let t0 = std::time::Instant::now();
        for _ in 0..reps {
            s += kernel::sum_of_squares(&net, &net.params, &norm.columns, &norm.target);
        }
        let ss = t0.elapsed().as_secs_f64() / reps as f64;
        println!(
            "{kind:?} {act:?} n={n} P={} N={}: normal eq {:.2} ms, sse {:.2} ms ({s:.1})",
            l.len(),
            norm.len(),
            ne * 1e3,
            ss * 1e3
        );
    }
}
