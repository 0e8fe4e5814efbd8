//! `PgnnController`: the sampled-data controller of the paper's Fig. 2 (corrected PID
//! feedback plus recursive inversion-based feedforward, optional dither) as an FMI 2.0
//! co-simulation FMU, to drop next to any plant in any FMI 2.0 importer.
//!
//! Sampled-data semantics: at a communication point `t_k` the outputs (`u`, `u_ff`,
//! `u_fb`, `r`, `e`) are those of sample `k` computed from the input `y` set at `t_k`
//! (direct feedthrough, declared in ModelStructure); they are held over the step;
//! `fmi2DoStep` commits sample `k` (controller states) and moves to `k + h/ts`.
//!
//! The reference is internal (a preset or custom third-order back-and-forth motion) or
//! external: the host sets `r_next` = `r(t_k + ts)` at each point, since the
//! feedforward needs the reference one sample ahead.

mod model;
mod variables;

pub use model::PgnnController;

fmu_export::export_fmi2!(PgnnController);
