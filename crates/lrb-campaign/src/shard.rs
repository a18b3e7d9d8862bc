//! Splitting a campaign over independent jobs: `--shard k/N` gives job `k` (1-based)
//! its records. Records, not runs, are split: a hunt-and-fill schedule is sequential
//! per record, so a record's whole schedule stays in one shard.
//!
//! The split is longest processing time first over the records' time steps: records in
//! decreasing length (ties by name) each go to the shard with the least work so far
//! (ties to the lowest index). It depends only on the record set, so every job of an
//! array computes the same split.

use serde::{Deserialize, Serialize};

/// Job `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// Parses `k/N` with `1 <= k <= N`.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("--shard `{s}`: expected k/N with 1 <= k <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// The shard (1-based) of each record, given `(name, time steps)` per record.
pub fn assign(records: &[(String, usize)], count: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..records.len()).collect();
    order.sort_by(|&a, &b| {
        records[b]
            .1
            .cmp(&records[a].1)
            .then_with(|| records[a].0.cmp(&records[b].0))
    });
    let mut load = vec![0usize; count.max(1)];
    let mut out = vec![1; records.len()];
    for i in order {
        let k = (0..load.len()).min_by_key(|&k| (load[k], k)).unwrap_or(0);
        load[k] += records[i].1;
        out[i] = k + 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_reject_bad_specs() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().unwrap_err().contains(bad));
        }
    }

    #[test]
    fn every_record_lands_in_exactly_one_shard_balanced_by_length() {
        let recs: Vec<(String, usize)> = [9, 1, 5, 5, 3, 8, 2]
            .iter()
            .enumerate()
            .map(|(i, &n)| (format!("R{i}"), n))
            .collect();
        let a = assign(&recs, 3);
        assert_eq!(a.len(), recs.len());
        let load = |k: usize| -> usize {
            recs.iter()
                .zip(&a)
                .filter(|(_, s)| **s == k)
                .map(|(r, _)| r.1)
                .sum()
        };
        // LPT: 9 | 8 | 5, then 5 -> shard 3 (10), 3 -> shard 2 (11), 2 -> 1 (11), 1 -> 3.
        assert_eq!([load(1), load(2), load(3)], [11, 11, 11]);
        // The order of the input does not matter.
        let mut rev = recs.clone();
        rev.reverse();
        let b = assign(&rev, 3);
        for (i, r) in recs.iter().enumerate() {
            let j = rev.iter().position(|x| x.0 == r.0).unwrap();
            assert_eq!(a[i], b[j]);
        }
    }
}
