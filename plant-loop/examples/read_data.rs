//! Reads a data file as `pgnn train --data` does and prints what it holds, for measuring
//! the reader alone (docs/own_motor.md: the peak memory of 10^7 samples):
//! `cargo run --release -p pgnn-plant-loop --example read_data -- FILE [--ts T]`.

use std::path::Path;

use pgnn_plant_loop::data::{DataSpec, read_identification_data};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: read_data FILE [--ts T]");
        std::process::exit(2);
    };
    let ts = match args.get(1).map(String::as_str) {
        Some("--ts") => args.get(2).and_then(|t| t.parse().ok()),
        _ => None,
    };
    let spec = DataSpec {
        ts,
        ..DataSpec::default()
    };
    match read_identification_data(Path::new(path), &spec) {
        Ok(d) => println!("{} samples at ts = {} s", d.u.len(), d.ts),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
