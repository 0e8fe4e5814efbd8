use pgnn_network::{Activation, Kind};
use pgnn_physics::evaluation::tracking_mae;
use pgnn_physics::identification::*;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::trajectory::Preset;
use pgnn_training::train::{TrainConfig, train};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = Kind::from_name(&args[1]).unwrap();
    let act = Activation::from_name(&args[2]).unwrap();
    let hidden: usize = args[3].parse().unwrap();
    let restarts: usize = args[4].parse().unwrap();
    let plant = PlantParams::default();
    let data = run_experiment(&plant, &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    let fric = fit_friction(&data, split.train.clone());
    println!("fric test mse {:.4}", data.mse(&fric, split.test.clone()));
    let mut cfg = TrainConfig::paper(kind, act, hidden, 1);
    cfg.restarts = restarts;
    let t0 = std::time::Instant::now();
    let tr = train(&data, &split, &cfg, &fric, &|| {});
    let el = t0.elapsed();
    let epochs: usize = tr.candidates.iter().map(|c| c.epochs).sum();
    println!(
        "{} restarts in {:?}, {} epochs total, {:.2} ms/epoch (2 cores)",
        restarts,
        el,
        epochs,
        el.as_secs_f64() * 1e3 / epochs as f64
    );
    for c in &tr.candidates {
        let mae = tracking_mae(&plant, &c.network, Preset::Nominal, TS).unwrap() * 1e6;
        println!(
            "  r{:2} ep {:4} {:?} train {:.4} val {:.4} test {:.4} guard {:?} MAE nominal {:.3}",
            c.restart,
            c.epochs,
            c.termination,
            c.train_mse,
            c.validation_mse,
            c.test_mse,
            c.guard,
            mae
        );
    }
    let b = tr.best();
    println!(
        "selected r{} (best val r{}), rejected {}",
        tr.selected,
        tr.best_validation,
        tr.rejected()
    );
    for p in Preset::ALL {
        println!(
            "  {:?} MAE {:.3} um",
            p,
            tracking_mae(&plant, &b.network, p, TS).unwrap() * 1e6
        );
    }
    if let Some(w) = b.network.physical_weights() {
        println!("physics weights {:?}", w);
    }
}
