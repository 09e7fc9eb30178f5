//! `--shard K/N`: a deterministic partition of the runs by id.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::id::shard_key;

/// Shard `index` of `count` (1-based, as in `--shard 2/8`). A run belongs to shard K/N
/// when its id, read as a 64-bit hex number, is `K - 1` modulo N; the N shards are
/// therefore disjoint and together hold every run, and which shard a run is in depends on
/// its id alone (not on the order of the sweep file or on the other runs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Shard {
    index: u32,
    count: u32,
}

impl Shard {
    /// The whole sweep (1/1).
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`; needs `1 <= index <= count`.
    pub fn new(index: u32, count: u32) -> Result<Shard, String> {
        if count == 0 {
            return Err("the shard count N must be at least 1".into());
        }
        if index == 0 || index > count {
            return Err(format!(
                "the shard index K must be in 1..={count} (K is 1-based), found {index}"
            ));
        }
        Ok(Shard { index, count })
    }

    /// K (1-based).
    pub fn index(&self) -> u32 {
        self.index
    }

    /// N.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// True for 1/1.
    pub fn is_all(&self) -> bool {
        self.count == 1
    }

    /// Whether the run with this id belongs to this shard.
    pub fn contains(&self, id: &str) -> bool {
        shard_key(id) % u64::from(self.count) == u64::from(self.index - 1)
    }
}

impl Default for Shard {
    fn default() -> Self {
        Shard::ALL
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| format!("`{text}` is not of the form K/N (for example 2/8)"))?;
        let k: u32 = k
            .trim()
            .parse()
            .map_err(|_| format!("`{k}` in `{text}` is not a shard index"))?;
        let n: u32 = n
            .trim()
            .parse()
            .map_err(|_| format!("`{n}` in `{text}` is not a shard count"))?;
        Shard::new(k, n)
    }
}

impl TryFrom<String> for Shard {
    type Error = String;
    fn try_from(text: String) -> Result<Self, Self::Error> {
        text.parse()
    }
}

impl From<Shard> for String {
    fn from(shard: Shard) -> String {
        shard.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn parses_one_based_k_over_n() {
        assert_eq!("2/8".parse::<Shard>().unwrap(), Shard::new(2, 8).unwrap());
        assert!("0/8".parse::<Shard>().is_err());
        assert!("9/8".parse::<Shard>().is_err());
        assert!("1/0".parse::<Shard>().is_err());
        assert!("3".parse::<Shard>().is_err());
        assert_eq!(Shard::new(3, 4).unwrap().to_string(), "3/4");
    }

    #[test]
    fn membership_is_the_id_modulo_n() {
        // 0x...0a = 10: 10 mod 4 = 2, so shard 3/4.
        let id = "000000000000000a";
        let owners: Vec<u32> = (1..=4)
            .filter(|&k| Shard::new(k, 4).unwrap().contains(id))
            .collect();
        assert_eq!(owners, vec![3]);
    }

    #[test]
    fn shards_of_a_thousand_ids_are_nearly_even() {
        let ids: Vec<String> = (0..1000u32)
            .map(|i| crate::id::sha256_hex(&i.to_string())[..16].to_owned())
            .collect();
        for k in 1..=4 {
            let shard = Shard::new(k, 4).unwrap();
            let n = ids.iter().filter(|id| shard.contains(id)).count();
            // Binomial(1000, 1/4): 250 +- 13.7; allow 5 sd.
            assert!((181..=319).contains(&n), "shard {k}/4 holds {n}");
        }
    }

    proptest! {
        #[test]
        fn every_id_lies_in_exactly_one_shard(keys in proptest::collection::vec(any::<u64>(), 1..200), n in 1u32..17) {
            let ids: Vec<String> = keys.iter().map(|k| format!("{k:016x}")).collect();
            let shards: Vec<Shard> = (1..=n).map(|k| Shard::new(k, n).unwrap()).collect();
            let mut union = 0usize;
            for id in &ids {
                let owners = shards.iter().filter(|s| s.contains(id)).count();
                prop_assert_eq!(owners, 1, "id {} lies in {} shards", id, owners);
                union += owners;
            }
            prop_assert_eq!(union, ids.len());
        }
    }
}
