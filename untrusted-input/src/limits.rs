//! The bounds on what an archive or a text file from someone else may cost, with the names
//! the errors quote and the `pgnn` flags that raise them.

use std::fmt;

/// How much an input may unpack to and hold. The defaults are far above any FMU or SSP
/// of this project or the FMI cross-check set (tens of MiB) and far below what would
/// exhaust a machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Bytes all entries of one archive may unpack to, together.
    pub max_unpacked_size: u64,
    /// Entries (files and folders) one archive may hold.
    pub max_entries: u64,
    /// Unpacked over compressed bytes of one entry, checked once the entry has unpacked
    /// [`Limits::RATIO_FLOOR`] bytes (small files compress well and harm no one).
    pub max_ratio: u64,
    /// Bytes of one text file read whole (an SSD, a modelDescription.xml, an `.ssv`, a
    /// model file).
    pub max_text_size: u64,
}

impl Limits {
    /// An entry's ratio is checked only past this many unpacked bytes.
    pub const RATIO_FLOOR: u64 = 1 << 20;

    /// The value of `limit`.
    pub fn get(&self, limit: Limit) -> u64 {
        match limit {
            Limit::UnpackedSize => self.max_unpacked_size,
            Limit::Entries => self.max_entries,
            Limit::Ratio => self.max_ratio,
            Limit::TextSize => self.max_text_size,
        }
    }
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_unpacked_size: 1 << 30,
            max_entries: 10_000,
            max_ratio: 200,
            max_text_size: 64 << 20,
        }
    }
}

/// One of the [`Limits`], by the name errors and flags use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    UnpackedSize,
    Entries,
    Ratio,
    TextSize,
}

impl Limit {
    /// The name, which is also the `pgnn` flag without its dashes: `max-unpacked-size`.
    pub fn name(self) -> &'static str {
        match self {
            Limit::UnpackedSize => "max-unpacked-size",
            Limit::Entries => "max-entries",
            Limit::Ratio => "max-ratio",
            Limit::TextSize => "max-text-size",
        }
    }

    /// `value` as this limit counts it (bytes as a size, the rest as numbers).
    pub fn format(self, value: u64) -> String {
        match self {
            Limit::UnpackedSize | Limit::TextSize => format_size(value),
            Limit::Entries => value.to_string(),
            Limit::Ratio => format!("{value}:1"),
        }
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

const UNITS: [(&str, u32); 4] = [("KiB", 10), ("MiB", 20), ("GiB", 30), ("TiB", 40)];

/// A byte count as `64 MiB` when it is a whole number of a binary unit, else in bytes.
pub fn format_size(bytes: u64) -> String {
    for (unit, shift) in UNITS.iter().rev() {
        if bytes >= 1 << shift && bytes % (1 << shift) == 0 {
            return format!("{} {unit}", bytes >> shift);
        }
    }
    format!("{bytes} bytes")
}

/// Parses a size: a number of bytes, optionally with a binary unit `K`, `M`, `G`, `T`
/// (also written `KiB`, `MB`, ...: all are powers of 1024), e.g. `512M`, `2GiB`, `4096`.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t.find(|c: char| !c.is_ascii_digit()).unwrap_or(t.len());
    let (digits, unit) = t.split_at(split);
    let number: u64 = digits
        .parse()
        .map_err(|_| format!("\"{text}\" is not a size (a number of bytes, or with K, M, G, T)"))?;
    let shift = match unit.trim().to_ascii_uppercase().as_str() {
        "" | "B" => 0,
        "K" | "KB" | "KIB" => 10,
        "M" | "MB" | "MIB" => 20,
        "G" | "GB" | "GIB" => 30,
        "T" | "TB" | "TIB" => 40,
        _ => {
            return Err(format!(
                "\"{text}\": unknown unit \"{unit}\" (K, M, G or T)"
            ));
        }
    };
    number
        .checked_mul(1 << shift)
        .ok_or_else(|| format!("\"{text}\" is too large"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_print_in_binary_units() {
        assert_eq!(parse_size("4096"), Ok(4096));
        assert_eq!(parse_size("512M"), Ok(512 << 20));
        assert_eq!(parse_size("2GiB"), Ok(2 << 30));
        assert_eq!(parse_size("3 kb"), Ok(3 << 10));
        assert!(parse_size("1.5G").unwrap_err().contains("unknown unit"));
        assert!(parse_size("lots").unwrap_err().contains("not a size"));
        assert!(
            parse_size("99999999999T")
                .unwrap_err()
                .contains("too large")
        );
        assert_eq!(format_size(1 << 30), "1 GiB");
        assert_eq!(format_size(64 << 20), "64 MiB");
        assert_eq!(format_size(1000), "1000 bytes");
        assert_eq!(Limit::Ratio.format(200), "200:1");
    }
}
