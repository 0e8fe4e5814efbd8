use pgnn_physics::feedforward::*;
use pgnn_physics::identification::*;
use pgnn_physics::trajectory::*;
use pgnn_physics::evaluation::tracking_mae;
use pgnn_physics::*;
fn main() {
    let amp: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(0.1);
    let plant = PlantParams::with_ripple_amplitude(amp);
    let t0 = std::time::Instant::now();
    let data = run_experiment(&plant, &ExperimentConfig::paper(1)).unwrap();
    println!("experiment {} samples in {:?}", data.u.len(), t0.elapsed());
    let split = Split::paper(data.usable());
    let mass = fit_mass(&data, split.train.clone());
    let fric = fit_friction(&data, split.train.clone());
    println!("mass {:?}\nfric {:?}", mass, fric);
    println!("mse none {:.4e} mass {:.4e} fric {:.4e}", data.mse(&NoFeedforward, split.test.clone()), data.mse(&mass, split.test.clone()), data.mse(&fric, split.test.clone()));
    let ideal = IdealFeedforward { plant: plant.clone(), ts: TS };
    for p in Preset::ALL {
        let c = BackAndForth::preset(p, TS);
        println!("{:?} durations {:?} dwell {} cycle {}", p, c.motion().durations(), c.dwell_samples(), c.cycle_samples());
        let t0 = std::time::Instant::now();
        let none = tracking_mae(&plant, NoFeedforward, p, TS).unwrap();
        let el = t0.elapsed();
        println!("  MAE um: none {:.3} mass {:.3} fric {:.3} ideal {:.3}  ({:?} for {} samples)", none*1e6,
          tracking_mae(&plant, mass, p, TS).unwrap()*1e6, tracking_mae(&plant, fric, p, TS).unwrap()*1e6, tracking_mae(&plant, ideal.clone(), p, TS).unwrap()*1e6, el, c.cycle_samples());
    }
}
