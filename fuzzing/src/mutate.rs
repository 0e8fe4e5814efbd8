//! A deterministic mutator for the stable runner: byte-level mutations (bit flips,
//! interesting bytes, deletions, duplications, splices) and token-level ones for the text
//! formats the targets read (XML, JSON, CSV markup; boundary numbers), stacked a few at a
//! time. The same seed gives the same mutants on every machine, so a failure in CI
//! reproduces locally.

/// The longest mutant (bytes): far beyond any seed, far below any cap of a reader.
pub const MAX_LEN: usize = 1 << 20;

/// Bytes that change the meaning of text formats.
const BYTES: &[u8] = b"\0\xff\"'<>/=&;,\n\r\t {}[]:-+.0123456789eE\\";

/// Markup and values that the formats give meaning to.
const TOKENS: &[&str] = &[
    "<",
    ">",
    "</",
    "/>",
    "=\"",
    "\"",
    "&amp;",
    "&#0;",
    "&#x110000;",
    "&unknown;",
    "<![CDATA[",
    "]]>",
    "<?xml version=\"1.0\"?>",
    "<!DOCTYPE a [<!ENTITY e \"x\">]>",
    "&e;",
    "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"",
    "<!--",
    "-->",
    "{",
    "}",
    "[",
    "]",
    ":",
    "null",
    "true",
    "false",
    "\"kind\":",
    "\"hidden\":",
    "\"params\":",
    "\"ts\":",
    "\"state\":",
    ",",
    "\n",
    "\r\n",
    "\"\"",
    "time",
    "time,u,y\n",
];

/// Numbers at the edges: zero, signs, rounding, overflow, non-finite spellings.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "0.5",
    "1e-300",
    "5e-324",
    "1e300",
    "1e308",
    "1.8e308",
    "1e999",
    "-1e999",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "Infinity",
    "2147483647",
    "2147483648",
    "-2147483649",
    "4294967296",
    "9223372036854775807",
    "9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "1e-9",
    "0.0001",
    "00000000000000000001",
];

/// xorshift64*: small, fast and the same everywhere.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed` (any value; zero is mapped to a fixed non-zero state).
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15 | 1)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// A mutant of `seeds[..]`: one seed with 1 to 8 stacked mutations (fewer more often).
pub fn mutant(rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
    let mut data = rng.pick(seeds).clone();
    let count = 1 + (rng.next_u64().trailing_zeros() as usize).min(7);
    for _ in 0..count {
        mutate_once(rng, &mut data, seeds);
    }
    data.truncate(MAX_LEN);
    data
}

fn mutate_once(rng: &mut Rng, data: &mut Vec<u8>, seeds: &[Vec<u8>]) {
    let len = data.len();
    let at = |rng: &mut Rng| if len == 0 { 0 } else { rng.below(len + 1) };
    match rng.below(9) {
        0 if len > 0 => {
            let i = rng.below(len);
            data[i] ^= 1 << rng.below(8);
        }
        1 if len > 0 => {
            let i = rng.below(len);
            data[i] = *rng.pick(BYTES);
        }
        2 if len > 0 => {
            let i = rng.below(len);
            let n = (1 + rng.below(16)).min(len - i);
            data.drain(i..i + n);
        }
        3 if len > 0 => {
            let i = rng.below(len);
            let n = (1 + rng.below(64)).min(len - i);
            let chunk = data[i..i + n].to_vec();
            let j = at(rng);
            data.splice(j..j, chunk);
        }
        4 => {
            let j = at(rng);
            data.splice(j..j, rng.pick(TOKENS).bytes());
        }
        5 => replace_number(rng, data),
        6 => {
            let other = rng.pick(seeds);
            let j = at(rng);
            let k = if other.is_empty() {
                0
            } else {
                rng.below(other.len() + 1)
            };
            data.truncate(j);
            data.extend_from_slice(&other[k..]);
        }
        7 if len > 0 => data.truncate(rng.below(len)),
        _ => {
            // A run of one byte, repeated: deep nesting, long names, many fields.
            let b = *rng.pick(b"<[{,\n\"a0");
            let n = 1 << rng.below(13);
            let j = at(rng);
            data.splice(j..j, std::iter::repeat_n(b, n));
        }
    }
}

/// Whether `b` continues a number (digits, signs, dots, exponents).
fn numeric(b: u8) -> bool {
    b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.' | b'e' | b'E')
}

/// The numbers of `data` as byte ranges: runs of [`numeric`] bytes that start with a
/// digit or a sign.
fn numbers(data: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < data.len() {
        let starts = data[i].is_ascii_digit()
            || (data[i] == b'-' && data.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !numeric(data[i - 1])) {
            let mut end = i + 1;
            while end < data.len() && numeric(data[end]) {
                end += 1;
            }
            out.push(i..end);
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// Replaces a random number of `data` by one of [`NUMBERS`], or inserts one if there is
/// none.
fn replace_number(rng: &mut Rng, data: &mut Vec<u8>) {
    let value = rng.pick(NUMBERS).as_bytes();
    let found = numbers(data);
    if found.is_empty() {
        let j = rng.below(data.len() + 1);
        data.splice(j..j, value.iter().copied());
        return;
    }
    data.splice(rng.pick(&found).clone(), value.iter().copied());
}

/// Every input that replaces one number of `seed` by one of `NUMBERS`: each field of a
/// state, attribute of a description, cell of a CSV at each edge value, in order.
pub fn edge_values(seed: &[u8]) -> impl Iterator<Item = Vec<u8>> + '_ {
    numbers(seed).into_iter().flat_map(move |range| {
        NUMBERS.iter().map(move |value| {
            let mut data = seed.to_vec();
            data.splice(range.clone(), value.bytes());
            data
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_mutants_and_they_differ_from_the_seed() {
        let seeds = vec![b"time,u,y\n0,1.5,2\n".to_vec(), b"<a b=\"1\"/>".to_vec()];
        let run = |seed| {
            let mut rng = Rng::new(seed);
            (0..200)
                .map(|_| mutant(&mut rng, &seeds))
                .collect::<Vec<_>>()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
        let mutants = run(7);
        let changed = mutants.iter().filter(|m| !seeds.contains(m)).count();
        assert!(changed > 180, "{changed} of 200 differ from the seeds");
        assert!(mutants.iter().all(|m| m.len() <= MAX_LEN));
        // Numbers are replaced by edge values.
        assert!(mutants.iter().any(|m| m.windows(4).any(|w| w == b"1e99")));
    }

    #[test]
    fn every_number_of_a_seed_takes_every_edge_value() {
        let seed = b"{\"k\":250,\"x\":[-1.5e-3,2]}";
        let all: Vec<Vec<u8>> = edge_values(seed).collect();
        assert_eq!(all.len(), 3 * NUMBERS.len());
        assert_eq!(all[0], b"{\"k\":0,\"x\":[-1.5e-3,2]}");
        let last = format!(
            "{{\"k\":250,\"x\":[-1.5e-3,{}]}}",
            NUMBERS[NUMBERS.len() - 1]
        );
        assert_eq!(all[all.len() - 1], last.as_bytes());
        assert!(all.contains(&b"{\"k\":9223372036854775807,\"x\":[-1.5e-3,2]}".to_vec()));
        assert!(all.contains(&b"{\"k\":250,\"x\":[NaN,2]}".to_vec()));
    }
}
