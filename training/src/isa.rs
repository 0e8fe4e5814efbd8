//! The instruction set the training kernels run with, chosen once per
//! process: the best this CPU has (AVX-512, else AVX2 with FMA, else the portable code),
//! or the one the environment variable `PGNN_ISA` names (`avx512`, `avx2` or `scalar`),
//! if the CPU has it. A request the CPU cannot run is ignored (the best is used, and
//! [`describe`] says so), so no setting can reach an instruction the CPU lacks.
//!
//! AVX-512 and AVX2 give the same bits (each entry of `J'J` is the same fused chain of
//! multiply-adds over the samples, only the register tiles differ); the portable code
//! multiplies and adds unfused on x86-64 and so differs from them by rounding.

use std::sync::atomic::{AtomicU8, Ordering};

/// The name of the environment variable that forces an instruction set.
pub const ENV: &str = "PGNN_ISA";

/// An instruction set of the kernels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Isa {
    /// AVX-512F (x86-64).
    Avx512,
    /// AVX2 and FMA (x86-64).
    Avx2,
    /// Portable Rust, as the compiler's target features allow (SSE2 on x86-64).
    Scalar,
}

impl Isa {
    /// All, best first.
    pub const ALL: [Isa; 3] = [Isa::Avx512, Isa::Avx2, Isa::Scalar];

    /// `avx512`, `avx2`, `scalar` (as `PGNN_ISA` takes them).
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Scalar => "scalar",
        }
    }

    /// The instruction set `name` names ([`Self::name`]; `portable` for `scalar`).
    pub fn parse(name: &str) -> Option<Isa> {
        match name.trim().to_ascii_lowercase().as_str() {
            "avx512" | "avx-512" | "avx512f" => Some(Isa::Avx512),
            "avx2" => Some(Isa::Avx2),
            "scalar" | "portable" => Some(Isa::Scalar),
            _ => None,
        }
    }

    /// Whether this CPU can run it.
    pub fn supported(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Avx512 | Isa::Avx2 => false,
            Isa::Scalar => true,
        }
    }

    /// The best this CPU has.
    pub fn best() -> Isa {
        Self::ALL
            .into_iter()
            .find(|i| i.supported())
            .unwrap_or(Isa::Scalar)
    }

    /// Those this CPU can run, best first.
    pub fn available() -> Vec<Isa> {
        Self::ALL.into_iter().filter(|i| i.supported()).collect()
    }

    fn code(self) -> u8 {
        match self {
            Isa::Avx512 => 1,
            Isa::Avx2 => 2,
            Isa::Scalar => 3,
        }
    }

    fn from_code(c: u8) -> Option<Isa> {
        Self::ALL.into_iter().find(|i| i.code() == c)
    }
}

impl std::fmt::Display for Isa {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// 0 until chosen.
static CURRENT: AtomicU8 = AtomicU8::new(0);

/// What `PGNN_ISA` asks for: `None` when unset or empty, `Some(Err(value))` when it names
/// none of them.
pub fn requested() -> Option<Result<Isa, String>> {
    let v = std::env::var(ENV).ok()?;
    if v.trim().is_empty() {
        return None;
    }
    Some(Isa::parse(&v).ok_or(v))
}

/// The instruction set chosen from `request` ([`requested`]) on this CPU.
fn choose(request: Option<Result<Isa, String>>) -> Isa {
    match request {
        Some(Ok(isa)) if isa.supported() => isa,
        _ => Isa::best(),
    }
}

/// The instruction set the kernels use (chosen on the first call: `PGNN_ISA` if the CPU
/// has it, else the best; or as [`force`] set it).
pub fn current() -> Isa {
    if let Some(isa) = Isa::from_code(CURRENT.load(Ordering::Relaxed)) {
        return isa;
    }
    let isa = choose(requested());
    // Another thread may have chosen (or forced) meanwhile: keep the first.
    match CURRENT.compare_exchange(0, isa.code(), Ordering::Relaxed, Ordering::Relaxed) {
        Ok(_) => isa,
        Err(c) => Isa::from_code(c).unwrap_or(isa),
    }
}

/// Makes the kernels use `isa` from now on (benchmarks comparing instruction sets in one
/// run); the one used before. Results differ between the portable code and the others
/// by rounding, so switch between trainings, not inside one.
///
/// # Errors
/// If this CPU cannot run `isa` (nothing changes).
pub fn force(isa: Isa) -> Result<Isa, String> {
    if !isa.supported() {
        return Err(format!("this CPU cannot run the {isa} kernels"));
    }
    let before = current();
    CURRENT.store(isa.code(), Ordering::Relaxed);
    Ok(before)
}

/// The CPU's model name (`/proc/cpuinfo` on Linux), if known.
pub fn cpu_model() -> Option<String> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    info.lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == "model name").then(|| v.trim().to_owned())
        })
        .filter(|m| !m.is_empty())
}

/// Why the current instruction set is the one in use: `the best this CPU has`, or
/// `forced by PGNN_ISA=avx2, best avx512`, say.
pub fn how_chosen() -> String {
    let isa = current();
    let best = Isa::best();
    match requested() {
        Some(Ok(r)) if r == isa && r != best => {
            format!("forced by {ENV}={}, best {best}", r.name())
        }
        Some(Ok(r)) if r != isa => format!("{ENV}={} not available here, best {best}", r.name()),
        Some(Err(v)) => format!("{ENV}={v:?} not understood, best {best}"),
        _ if isa != best => format!("forced, best {best}"),
        _ => "the best this CPU has".to_owned(),
    }
}

/// The CPU's model name, or its architecture when the model is not known.
pub fn cpu() -> String {
    cpu_model().unwrap_or_else(|| std::env::consts::ARCH.to_owned())
}

/// The CPU and the instruction set the training runs with, for reports:
/// `AMD EPYC 7551 32-Core Processor, avx2 (the best this CPU has)`; with the kernel's
/// tile, [`crate::kernel::describe`].
pub fn describe() -> String {
    format!("{}, {} ({})", cpu(), current().name(), how_chosen())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_requests_fall_back_to_what_the_cpu_has() {
        for isa in Isa::ALL {
            assert_eq!(Isa::parse(isa.name()), Some(isa));
            assert_eq!(Isa::from_code(isa.code()), Some(isa));
        }
        assert_eq!(Isa::parse(" AVX2 "), Some(Isa::Avx2));
        assert_eq!(Isa::parse("sse9"), None);
        assert!(Isa::Scalar.supported());
        assert!(Isa::best().supported());
        assert_eq!(Isa::available()[0], Isa::best());
        for isa in Isa::ALL {
            let chosen = choose(Some(Ok(isa)));
            assert_eq!(chosen, if isa.supported() { isa } else { Isa::best() });
        }
        assert_eq!(choose(Some(Err("sse9".into()))), Isa::best());
        assert_eq!(choose(None), Isa::best());
        assert!(describe().contains(current().name()));
    }
}
