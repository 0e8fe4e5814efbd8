//! As in `fuzzing/build.rs`: both FMU crates define the `fmi2*` symbols and the targets
//! never call them by name, so the duplicates are allowed for these binaries.

fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg-bins=-Wl,--allow-multiple-definition");
    }
}
