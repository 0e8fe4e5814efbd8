//! The zero-phase prefilter of `pgnn train --prefilter` on numbers from stdin, one a line,
//! written to stdout one a line (shortest round-trip form): for checking it against
//! `scipy.signal.sosfiltfilt` (tests/test_measurement.py).
//!
//! ```text
//! filtfilt ORDER CUTOFF_HZ TS < x.txt > y.txt
//! ```

use std::io::{BufRead, Write};

use pgnn_training::prefilter::ZeroPhaseLowPass;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [order, cutoff, ts] = args.as_slice() else {
        eprintln!("usage: filtfilt ORDER CUTOFF_HZ TS < x.txt");
        std::process::exit(2);
    };
    let f = ZeroPhaseLowPass::butterworth(
        order.parse().expect("an order"),
        cutoff.parse().expect("a cutoff in Hz"),
        ts.parse().expect("a sample time in s"),
    )
    .unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let x: Vec<f64> = std::io::stdin()
        .lock()
        .lines()
        .map(|l| l.expect("a line").trim().parse().expect("a number"))
        .collect();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for y in f.filtfilt(&x) {
        writeln!(out, "{y:?}").expect("stdout");
    }
}
