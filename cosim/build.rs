//! Compiles the C shim that formats the FMI logger's variadic messages (Rust cannot define
//! a C-variadic function on stable).

fn main() {
    println!("cargo:rerun-if-changed=csrc/logger_shim.c");
    cc::Build::new()
        .file("csrc/logger_shim.c")
        .warnings(true)
        .compile("pgnn_cosim_logger_shim");
}
