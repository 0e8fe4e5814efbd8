//! Compiles the logger shim (`csrc/logger_shim.c`) when the `logger-shim` feature is on: Rust
//! cannot define a C-variadic function on stable. Without the feature (the FMU side) the
//! crate is plain Rust and needs no C compiler.

fn main() {
    #[cfg(feature = "logger-shim")]
    {
        println!("cargo:rerun-if-changed=csrc/logger_shim.c");
        cc::Build::new()
            .file("csrc/logger_shim.c")
            .warnings(true)
            .extra_warnings(true)
            .compile("fmi2_abi_logger_shim");
    }
}
