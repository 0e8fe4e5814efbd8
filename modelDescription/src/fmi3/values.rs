//! Values as the XML spells them: the typed `start`, `min`, `max` and `nominal` of the
//! fifteen variable types, and the `xs:list`s that hold array start values.

/// A value type of an FMI 3.0 attribute: written in the schema's spelling (doubles as
/// `INF`, `-INF`, `NaN`, exactly round-tripping) and parsed back.
pub trait XmlValue: Sized + Clone + PartialEq + std::fmt::Debug {
    fn to_xml(&self) -> String;
    fn from_xml(text: &str) -> Result<Self, String>;
}

impl XmlValue for f64 {
    fn to_xml(&self) -> String {
        crate::xml_f64::format(*self)
    }
    fn from_xml(text: &str) -> Result<Self, String> {
        text.trim()
            .parse()
            .map_err(|e| format!("\"{text}\" is not an xs:double: {e}"))
    }
}

impl XmlValue for f32 {
    fn to_xml(&self) -> String {
        let v = *self;
        if v.is_nan() {
            "NaN".to_owned()
        } else if v.is_infinite() {
            if v > 0.0 { "INF" } else { "-INF" }.to_owned()
        } else if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
            v.to_string()
        } else {
            format!("{v:e}")
        }
    }
    fn from_xml(text: &str) -> Result<Self, String> {
        text.trim()
            .parse()
            .map_err(|e| format!("\"{text}\" is not an xs:float: {e}"))
    }
}

macro_rules! integer_values {
    ($($t:ty => $xs:literal),*) => {$(
        impl XmlValue for $t {
            fn to_xml(&self) -> String {
                self.to_string()
            }
            fn from_xml(text: &str) -> Result<Self, String> {
                text.trim()
                    .parse()
                    .map_err(|e| format!("\"{text}\" is not an {}: {e}", $xs))
            }
        }
    )*};
}
integer_values!(
    i8 => "xs:byte", u8 => "xs:unsignedByte", i16 => "xs:short", u16 => "xs:unsignedShort",
    i32 => "xs:int", u32 => "xs:unsignedInt", i64 => "xs:long", u64 => "xs:unsignedLong"
);

impl XmlValue for bool {
    fn to_xml(&self) -> String {
        self.to_string()
    }
    /// `xs:boolean` also allows `1` and `0`.
    fn from_xml(text: &str) -> Result<Self, String> {
        match text.trim() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            other => Err(format!("\"{other}\" is not an xs:boolean")),
        }
    }
}

/// `xs:hexBinary`, the start value of a Binary variable.
impl XmlValue for Vec<u8> {
    fn to_xml(&self) -> String {
        self.iter().map(|b| format!("{b:02X}")).collect()
    }
    fn from_xml(text: &str) -> Result<Self, String> {
        let text = text.trim();
        let digits = text.as_bytes();
        if digits.len() % 2 != 0 {
            return Err(format!("\"{text}\" is not xs:hexBinary (odd length)"));
        }
        digits
            .chunks(2)
            .map(|pair| {
                std::str::from_utf8(pair)
                    .ok()
                    .and_then(|p| u8::from_str_radix(p, 16).ok())
                    .ok_or_else(|| format!("\"{text}\" is not xs:hexBinary"))
            })
            .collect()
    }
}

/// An optional attribute's text as a value.
pub(crate) fn parse_opt<T: XmlValue>(text: Option<&str>) -> Result<Option<T>, String> {
    text.map(T::from_xml).transpose()
}

/// A value as an optional attribute's text.
pub(crate) fn write_opt<T: XmlValue>(value: &Option<T>) -> Option<String> {
    value.as_ref().map(T::to_xml)
}

/// An `xs:list` (space-separated) attribute as values; absent is empty.
pub(crate) fn parse_list<T: XmlValue>(text: Option<&str>) -> Result<Vec<T>, String> {
    text.map_or(Ok(Vec::new()), |t| {
        t.split_whitespace().map(T::from_xml).collect()
    })
}

/// Values as an `xs:list` attribute; none is absent.
pub(crate) fn write_list<T: XmlValue>(values: &[T]) -> Option<String> {
    (!values.is_empty()).then(|| values.iter().map(T::to_xml).collect::<Vec<_>>().join(" "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_round_trip_in_the_schema_spelling() {
        for v in [0.0f32, 1.5, -2.25, 1e-9, 3.4e38, f32::MIN_POSITIVE] {
            assert_eq!(f32::from_xml(&v.to_xml()), Ok(v), "{}", v.to_xml());
        }
        assert_eq!(f32::INFINITY.to_xml(), "INF");
        assert_eq!(f64::from_xml("-INF"), Ok(f64::NEG_INFINITY));
        assert_eq!(i8::from_xml("-128"), Ok(-128));
        assert!(i8::from_xml("128").is_err());
        assert!(u64::from_xml("-1").is_err());
        assert_eq!(bool::from_xml("1"), Ok(true));
        assert_eq!(Vec::<u8>::from_xml("00ff1A"), Ok(vec![0, 255, 26]));
        assert_eq!(vec![0u8, 255, 26].to_xml(), "00FF1A");
        assert!(Vec::<u8>::from_xml("abc").is_err());
        assert_eq!(
            parse_list::<f64>(Some("1 2.5  INF")),
            Ok(vec![1.0, 2.5, f64::INFINITY])
        );
        assert_eq!(write_list(&[1.0f64, 1e-12]), Some("1 1e-12".into()));
        assert_eq!(write_list::<f64>(&[]), None);
    }
}
