//! `--shard K/N`: a deterministic, balanced partition of the runs: round-robin over the run
//! ids in sorted order.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Shard `index` of `count` (1-based, as in `--shard 2/8`).
///
/// Sort the ids of all the runs of the sweep; the run at place `r` (0-based) of that list
/// belongs to shard `r mod N + 1`. The N shards are therefore disjoint, together hold every
/// run, and hold `floor(M / N)` or `ceil(M / N)` of the M runs each. The assignment depends
/// on the set of run ids only (what [`Sweep::fingerprint`](crate::Sweep::fingerprint) covers
/// too), not on the order of the axes or of their values, and the same sweep gives the same
/// shards on every machine. The ids being hashes, sorted order is unrelated to the grid, so a
/// shard gets no systematic share of the costly runs (round-robin in expansion order would
/// give each shard one value of the fastest axis when its length is N).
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

    /// Whether the run at `rank` (its 0-based place among the sweep's ids sorted ascending)
    /// belongs to this shard.
    pub fn holds_rank(&self, rank: usize) -> bool {
        rank % self.count as usize == (self.index - 1) as usize
    }

    /// The positions in `ids` of the runs of this shard, ascending. `ids` are the ids of every
    /// run of the sweep, in any order, without repeats.
    pub fn members(&self, ids: &[&str]) -> Vec<usize> {
        if self.is_all() {
            return (0..ids.len()).collect();
        }
        let mut by_id: Vec<usize> = (0..ids.len()).collect();
        by_id.sort_unstable_by_key(|&i| ids[i]);
        let mut mine: Vec<usize> = by_id
            .into_iter()
            .enumerate()
            .filter(|&(rank, _)| self.holds_rank(rank))
            .map(|(_, i)| i)
            .collect();
        mine.sort_unstable();
        mine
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
    fn members_are_dealt_round_robin_in_sorted_id_order() {
        // Sorted: a(0) b(1) c(2) d(3) e(4); ranks 0 and 3 go to 1/3, 1 and 4 to 2/3, 2 to 3/3.
        let ids = ["d", "b", "e", "a", "c"];
        let of = |k| Shard::new(k, 3).unwrap().members(&ids);
        assert_eq!(of(1), vec![0, 3]); // d, a
        assert_eq!(of(2), vec![1, 2]); // b, e
        assert_eq!(of(3), vec![4]); // c
        assert_eq!(Shard::ALL.members(&ids), vec![0, 1, 2, 3, 4]);
    }

    /// Distinct ids, shaped like run ids (16 hex digits).
    fn ids(keys: &std::collections::BTreeSet<u64>, shuffle: u64) -> Vec<String> {
        let mut ids: Vec<String> = keys.iter().map(|k| format!("{k:016x}")).collect();
        let n = ids.len().max(1) as u64;
        ids.rotate_left((shuffle % n) as usize);
        ids.reverse();
        ids
    }

    proptest! {
        #[test]
        fn shards_partition_the_runs_with_sizes_within_one(
            keys in proptest::collection::btree_set(any::<u64>(), 0..300),
            n in 1u32..40,
            shuffle in any::<u64>(),
        ) {
            let ids = ids(&keys, shuffle);
            let refs: Vec<&str> = ids.iter().map(String::as_str).collect();
            let mut owner = vec![0u32; ids.len()];
            let mut sizes = Vec::new();
            for k in 1..=n {
                let members = Shard::new(k, n).unwrap().members(&refs);
                prop_assert!(members.windows(2).all(|w| w[0] < w[1]), "not ascending");
                for &i in &members {
                    prop_assert_eq!(owner[i], 0, "run {} is in shards {} and {}", i, owner[i], k);
                    owner[i] = k;
                }
                sizes.push(members.len());
            }
            prop_assert!(owner.iter().all(|&k| k > 0), "a run in no shard");
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            prop_assert!(hi - lo <= 1, "sizes {:?}", sizes);
            prop_assert_eq!(sizes.iter().sum::<usize>(), ids.len());
        }

        #[test]
        fn the_assignment_depends_on_the_set_of_ids_only(
            keys in proptest::collection::btree_set(any::<u64>(), 1..200),
            n in 1u32..17,
            a in any::<u64>(),
            b in any::<u64>(),
        ) {
            // The same ids in two orders, asked twice each: every id keeps its shard.
            let shard_of = |ids: &[String]| {
                let refs: Vec<&str> = ids.iter().map(String::as_str).collect();
                let mut of = std::collections::BTreeMap::new();
                for k in 1..=n {
                    for i in Shard::new(k, n).unwrap().members(&refs) {
                        of.insert(ids[i].clone(), k);
                    }
                }
                of
            };
            let (x, y) = (ids(&keys, a), ids(&keys, b));
            let first = shard_of(&x);
            prop_assert_eq!(&first, &shard_of(&x));
            prop_assert_eq!(&first, &shard_of(&y));
        }
    }
}
