//! `--shard I/N`: which sets one of N runs takes. A set's shard is a fixed hash of its
//! name (SHA-256, not std's per-process randomized hasher), so the same set lands in the
//! same shard on every machine and in every run, whatever the other rows are.

use sha2::{Digest, Sha256};

/// Shard `index` (1-based, as Slurm array task ids `1-N` give it) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}` is not I/N (shard I of N, 1 <= I <= N)"))?;
        let index: u64 = i.trim().parse().map_err(|e| format!("shard `{i}`: {e}"))?;
        let count: u64 = n.trim().parse().map_err(|e| format!("count `{n}`: {e}"))?;
        if count == 0 || index == 0 || index > count {
            return Err(format!("shard {index}/{count}: need 1 <= I <= N"));
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The shard (1..=count) of the set named `name`.
pub fn shard_of(name: &str, count: u64) -> u64 {
    let digest = Sha256::digest(name.as_bytes());
    let mut first = [0u8; 8];
    first.copy_from_slice(&digest[..8]);
    u64::from_be_bytes(first) % count.max(1) + 1
}

impl Shard {
    pub fn contains(&self, name: &str) -> bool {
        shard_of(name, self.count) == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_refuses() {
        assert_eq!(
            "2/4".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 4 }
        );
        for bad in ["0/4", "5/4", "1/0", "x/2", "3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn every_set_is_in_exactly_one_shard_and_the_assignment_is_fixed() {
        let names: Vec<String> = (0..200).map(|i| format!("set-{i:04}")).collect();
        let mut sizes = [0usize; 4];
        for name in &names {
            let shards: Vec<u64> = (1..=4)
                .filter(|&i| Shard { index: i, count: 4 }.contains(name))
                .collect();
            assert_eq!(shards.len(), 1, "{name}: {shards:?}");
            sizes[(shards[0] - 1) as usize] += 1;
        }
        // A hash spreads the sets: no shard is empty or holds most of them.
        assert!(sizes.iter().all(|&n| (25..=75).contains(&n)), "{sizes:?}");
        // Fixed values (computed with Python's hashlib): a change of the hash, which would
        // move results between shards, fails here.
        assert_eq!(shard_of("low", 7), 5);
        assert_eq!(shard_of("low", 3), 3);
        assert_eq!(shard_of("set-0001", 5), 1);
        assert_eq!(shard_of("set-0001", 6), 3);
    }
}
