//! [`real_fields!`]: a model's Real parameters mapped to struct fields once, for both get
//! and set, so a value reference cannot read one field and write another.

/// Defines `fn real(&self, vr) -> Option<f64>` and `fn real_mut(&mut self, vr) -> Option<&mut f64>`
/// on a parameter struct from `VR_CONST => field` pairs:
///
/// ```ignore
/// impl Parameters {
///     fmu_export::real_fields! { vr::M => m, vr::FC => fc }
/// }
/// ```
#[macro_export]
macro_rules! real_fields {
    ($($vr:path => $field:ident),* $(,)?) => {
        fn real(&self, vr: u32) -> Option<f64> {
            match vr {
                $($vr => Some(self.$field),)*
                _ => None,
            }
        }

        fn real_mut(&mut self, vr: u32) -> Option<&mut f64> {
            match vr {
                $($vr => Some(&mut self.$field),)*
                _ => None,
            }
        }
    };
}
