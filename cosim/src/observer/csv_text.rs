//! The text of result CSV fields, appended to a byte buffer without allocating.
//!
//! Reals are written in the shortest form that parses back to the same `f64` (`ryu`):
//! `0.0`, `0.375`, `-1.5e-7`, `1e16`, `NaN`, `inf`; integers with `itoa`; booleans as
//! `1`/`0`; strings (and header names) quoted as RFC 4180 and the `csv` crate do when they
//! hold a comma, a quote or a line break.

use crate::buffer::Values;

/// Appends `x`: shortest round-trip digits, as `ryu` prints them.
pub fn push_real(out: &mut Vec<u8>, x: f64) {
    // ryu formats finite values only; its `format` would print NaN and infinities too, but
    // through a slower, checked path.
    if x.is_finite() {
        let mut buffer = ryu::Buffer::new();
        out.extend_from_slice(buffer.format_finite(x).as_bytes());
    } else if x.is_nan() {
        out.extend_from_slice(b"NaN");
    } else if x > 0.0 {
        out.extend_from_slice(b"inf");
    } else {
        out.extend_from_slice(b"-inf");
    }
}

pub fn push_integer(out: &mut Vec<u8>, i: i32) {
    let mut buffer = itoa::Buffer::new();
    out.extend_from_slice(buffer.format(i).as_bytes());
}

/// Appends `text`, in double quotes (inner quotes doubled) when it needs them.
pub fn push_text(out: &mut Vec<u8>, text: &str) {
    let needs_quotes = text
        .bytes()
        .any(|b| matches!(b, b',' | b'"' | b'\n' | b'\r'));
    if !needs_quotes {
        out.extend_from_slice(text.as_bytes());
        return;
    }
    out.push(b'"');
    for b in text.bytes() {
        if b == b'"' {
            out.push(b'"');
        }
        out.push(b);
    }
    out.push(b'"');
}

/// Appends value `i` of `values`.
pub fn push_value(out: &mut Vec<u8>, values: &Values, i: usize) {
    match values {
        Values::Real(v) => push_real(out, v[i]),
        Values::Integer(v) => push_integer(out, v[i]),
        Values::Boolean(v) => out.push(if v[i] { b'1' } else { b'0' }),
        Values::String(v) => push_text(out, &v[i]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn real(x: f64) -> String {
        let mut out = Vec::new();
        push_real(&mut out, x);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn reals_parse_back_to_the_identical_f64() {
        // Edge cases, then a deterministic spread over the whole range of bit patterns.
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            0.1,
            1e-4,
            1e-5,
            1e16,
            1e21,
            1e22,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            f64::from_bits(1),
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            0.1 + 0.2,
            1.0 / 3.0,
            -2.5e-300,
            123456789.0123,
        ];
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..200_000 {
            // xorshift64*: all exponents and mantissas, both signs.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            xs.push(f64::from_bits(state.wrapping_mul(0x2545_F491_4F6C_DD1D)));
        }
        for x in xs.into_iter().filter(|x| !x.is_nan()) {
            let text = real(x);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x:?} written as {text}");
            // Python's float() and numpy read the same text.
            assert!(!text.contains('+'), "{text}");
        }
    }

    #[test]
    fn special_values_and_short_forms() {
        assert_eq!(real(0.0), "0.0");
        assert_eq!(real(-0.0), "-0.0");
        assert_eq!(real(0.375), "0.375");
        assert_eq!(real(2.0), "2.0");
        assert_eq!(real(1e-7), "1e-7");
        assert_eq!(real(f64::NAN), "NaN");
        assert_eq!(real(f64::INFINITY), "inf");
        assert_eq!(real(f64::NEG_INFINITY), "-inf");
        assert!(real(f64::NAN).parse::<f64>().unwrap().is_nan());
        assert_eq!(real(f64::INFINITY).parse::<f64>().unwrap(), f64::INFINITY);
        assert_eq!(
            real(f64::NEG_INFINITY).parse::<f64>().unwrap(),
            f64::NEG_INFINITY
        );
    }

    #[test]
    fn text_is_quoted_only_when_needed() {
        let text = |s: &str| {
            let mut out = Vec::new();
            push_text(&mut out, s);
            String::from_utf8(out).unwrap()
        };
        assert_eq!(text("plant.y"), "plant.y");
        assert_eq!(text("a,b"), "\"a,b\"");
        assert_eq!(text("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(text("two\nlines"), "\"two\nlines\"");
        assert_eq!(text(""), "");
        let mut out = Vec::new();
        push_integer(&mut out, i32::MIN);
        push_value(&mut out, &Values::Boolean(vec![true, false]), 1);
        assert_eq!(out, b"-21474836480");
    }

    /// Quoting agrees with the `csv` crate (which wrote these files before).
    #[test]
    fn quoting_matches_the_csv_crate() {
        for s in ["x", "a,b", "q\"q", "cr\rlf\n", " spaced ", "semi;colon"] {
            let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
            w.write_record(["t", s]).unwrap();
            let expected = String::from_utf8(w.into_inner().unwrap()).unwrap();
            let mut out = b"t,".to_vec();
            push_text(&mut out, s);
            out.push(b'\n');
            assert_eq!(String::from_utf8(out).unwrap(), expected, "{s:?}");
        }
    }
}
