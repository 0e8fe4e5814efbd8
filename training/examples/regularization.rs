//! Plain, regularized and orthogonal PGNN-II on the paper's identification data:
//! `cargo run --release -p pgnn-training --example regularization -- METHOD [WEIGHT] [RESTARTS]`
//! with METHOD none, physics (WEIGHT a lambda or auto) or orthogonal (WEIGHT beta).
use pgnn_network::{Activation, Kind};
use pgnn_physics::identification::{ExperimentConfig, Split, fit_friction, run_experiment};
use pgnn_physics::params::PlantParams;
use pgnn_training::train::{TrainConfig, train};
use pgnn_training::{Lambda, Regularization};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let weight = args.get(2).map(String::as_str);
    let regularization = match args[1].as_str() {
        "none" => Regularization::None,
        "physics" => Regularization::Physics {
            lambda: match weight {
                None | Some("auto") => Lambda::Auto,
                Some(x) => Lambda::Fixed(x.parse().unwrap()),
            },
        },
        "orthogonal" => Regularization::Orthogonal {
            beta: weight.map_or(1.0, |x| x.parse().unwrap()),
        },
        m => panic!("unknown method {m}"),
    };
    let restarts = args.get(3).map_or(5, |x| x.parse().unwrap());
    let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let cfg = TrainConfig {
        restarts,
        regularization,
        ..TrainConfig::paper(Kind::Pgnn2, Activation::Tanh, 2, 1)
    };
    let t0 = std::time::Instant::now();
    let t = train(&data, &split, &cfg, &friction, &|| {});
    println!(
        "{:?} in {:.1} s; friction m {:.4} fv {:.4} fc {:.4}",
        regularization,
        t0.elapsed().as_secs_f64(),
        friction.m,
        friction.fv,
        friction.fc
    );
    if let Some(c) = &t.lcurve {
        for (i, p) in c.points.iter().enumerate() {
            println!(
                "  {} {:9.2e} fit {:.5} pen {:.4e}",
                if i == c.chosen { "->" } else { "  " },
                p.lambda,
                p.data_fit,
                p.penalty
            );
        }
    }
    for c in &t.candidates {
        let w = c.network.physical_weights().unwrap();
        println!(
            "{} r{} ep {:4} train {:.4} val {:.4} test {:.4} guard {} | m {:.4} u1 {:.4} r {:.1} r1 {:.1} fv {:.3} ({:.1},{:.1}) fc {:.3} ({:.3},{:.3})",
            if c.restart == t.selected { "*" } else { " " },
            c.restart,
            c.epochs,
            c.train_mse,
            c.validation_mse,
            c.test_mse,
            c.guard.passed(),
            w[0],
            w[1],
            w[2],
            w[3],
            (w[4] + w[5]) / 2.0,
            w[4],
            w[5],
            (w[6] + w[7]) / 2.0,
            w[6],
            w[7]
        );
    }
}
