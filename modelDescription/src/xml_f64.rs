//! Writing `xs:double` attributes.
//!
//! Rust's `Display` for `f64` writes `inf` (not the schema's `INF`) and spells 1e-12 with a
//! dozen zeros; this writes the shortest exact form instead. Parsing needs no helper: Rust's
//! `f64::from_str` accepts `INF`, `-INF`, `NaN` and exponents.

use serde::Serializer;

/// Formats a double the way the XML schema spells it, exactly round-tripping.
pub fn format(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "INF" } else { "-INF" }.to_owned()
    } else if value == 0.0 || (1e-4..1e15).contains(&value.abs()) {
        value.to_string()
    } else {
        format!("{value:e}")
    }
}

/// `serialize_with` helper for optional double attributes (absent ones are skipped by
/// `skip_serializing_if`, so `None` never reaches the writer in practice).
pub fn opt<S: Serializer>(value: &Option<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    match value {
        Some(v) => serializer.serialize_str(&format(*v)),
        None => serializer.serialize_none(),
    }
}

#[cfg(test)]
mod tests {
    use super::format;

    #[test]
    fn formats_round_trip_exactly() {
        for v in [
            0.0,
            1.0,
            -2.5,
            1e-12,
            1.5e300,
            0.1,
            123456.789,
            f64::MIN_POSITIVE,
        ] {
            let s = format(v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
        assert_eq!(format(1e-12), "1e-12");
        assert_eq!(format(0.001), "0.001");
        assert_eq!(format(f64::INFINITY), "INF");
        assert_eq!(format(f64::NEG_INFINITY), "-INF");
        assert_eq!("INF".parse::<f64>().unwrap(), f64::INFINITY);
        assert_eq!("-INF".parse::<f64>().unwrap(), f64::NEG_INFINITY);
    }
}
