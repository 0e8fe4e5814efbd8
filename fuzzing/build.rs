//! The fuzz targets link both FMU crates as rlibs, and each defines the `fmi2*` C symbols
//! (`fmu_export::export_fmi2!` must sit in the cdylib crate itself). The targets call the
//! generic `fmu_export::api` functions for each model type, never the symbols, so the
//! duplicate definitions are allowed for this crate's binaries (GNU ld and lld).

fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg=-Wl,--allow-multiple-definition");
    }
}
