//! Passes the target triple xtask is built for (this machine's) to the code, for the
//! `native` platform's messages.

fn main() {
    let triple = std::env::var("TARGET").unwrap_or_default();
    println!("cargo:rustc-env=XTASK_HOST_TRIPLE={triple}");
}
