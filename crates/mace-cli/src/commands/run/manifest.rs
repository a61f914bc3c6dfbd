//! `run.yaml`: everything needed to repeat a run directory — the exact command line, each
//! map with a fingerprint of its grid and its full resolved config, the seeds, strategies,
//! log detail and shard. `mace run --resume` checks a command against it and `mace merge`
//! checks that shard directories belong to one run. It does not run anything.

use super::csv_out::TrialKey;
use crate::configload::ConfigLayer;
use crate::error::bad_input;
use mace_core::{Truth, TruthGrid};
use mace_sim::{SimConfig, Strategy};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;
use std::str::FromStr;

/// File name of the manifest in a run directory.
pub const MANIFEST_FILE: &str = "run.yaml";

/// Version of the run-directory layout; bumped when manifest fields change meaning or the
/// CSVs change columns (2: `summary.csv` gained `explore_steps`, `explore_new_cells`, the
/// counters got their `windows.csv` definitions, `progress.csv` a step-0 row, and
/// `windows.csv` appeared).
pub const FORMAT_VERSION: u32 = 2;

/// How much each trial's MCAP log holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum LogDetail {
    /// No MCAP files.
    None,
    /// Robot poses, links, events and metrics every step; no grids, paths or markers.
    Summary,
    /// Everything: the true map, beliefs, paths, targets, frontiers, regions, corridors.
    Full,
}

impl LogDetail {
    /// The name used on the command line and in `run.yaml`.
    pub fn name(self) -> &'static str {
        match self {
            LogDetail::None => "none",
            LogDetail::Summary => "summary",
            LogDetail::Full => "full",
        }
    }
}

/// `--shard K/N`: the trials at canonical positions `K−1, K−1+N, K−1+2N, …`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// `K`, 1-based.
    pub index: u32,
    /// `N`.
    pub count: u32,
}

impl Shard {
    /// Whether the trial at canonical position `pos` belongs to this shard.
    pub fn contains(self, pos: usize) -> bool {
        pos % self.count as usize == (self.index - 1) as usize
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("--shard `{s}`: expected K/N with 1 <= K <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u32 = k.trim().parse().map_err(|_| bad())?;
        let count: u32 = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// One map of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapEntry {
    /// Name in every output (shipped name or file stem).
    pub name: String,
    /// The `--map` argument that named it.
    pub spec: String,
    /// Where it came from, in words.
    pub source: String,
    /// Width and height, cells.
    pub cells: [u32; 2],
    /// Metres per cell.
    pub resolution_m: f64,
    /// [`fingerprint`] of the grid, so a changed map file is noticed.
    pub truth_fnv1a64: String,
    /// Where the config came from: its layers joined by ` + ` (`configs/NAME.yaml
    /// (embedded)` or `defaults scaled to the map size`, then the `--config` file and each
    /// `--set`).
    pub config_source: String,
    /// The same layers, each with the fields it gave (the base gives every other field).
    /// Absent in directories written before layers existed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub config_layers: Vec<ConfigLayer>,
    /// The full resolved config.
    pub config: SimConfig,
}

/// The contents of `run.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`FORMAT_VERSION`].
    pub format: u32,
    /// The command that made the directory, shell-quoted.
    pub command: String,
    /// The maps, in canonical order.
    pub maps: Vec<MapEntry>,
    /// First seed.
    pub seed_base: u64,
    /// Number of seeds: `seed_base .. seed_base + seeds`.
    pub seeds: u64,
    /// Strategies, in canonical order.
    pub strategies: Vec<Strategy>,
    /// MCAP detail.
    pub log: LogDetail,
    /// The shard this directory holds, if any.
    pub shard: Option<Shard>,
    /// Number of trials this directory holds when complete.
    pub trials: usize,
    /// For a `mace merge` output: the shard directories it combines.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
}

impl Manifest {
    /// The YAML text, after a comment saying what the file is.
    pub fn to_yaml(&self) -> String {
        let body = serde_yaml::to_string(self).unwrap_or_default();
        format!(
            "# Written by `mace run`: the parameters of this run directory. `mace run --resume \
             --out DIR` checks a\n# command against it; `mace merge` checks that shards \
             belong to the same run.\n{body}"
        )
    }

    /// Reads `dir/run.yaml`.
    ///
    /// # Errors
    /// Bad input naming the file when it is missing, unreadable, not YAML of this layout, or
    /// holds an invalid config.
    pub fn read(dir: &Path) -> anyhow::Result<Manifest> {
        let path = dir.join(MANIFEST_FILE);
        let shown = path.display();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                bad_input(format!(
                    "{}: not a mace run directory (no {MANIFEST_FILE})",
                    dir.display()
                ))
            } else {
                bad_input(format!("{shown}: cannot read: {e}"))
            }
        })?;
        let m: Manifest = serde_yaml::from_str(&text).map_err(|e| {
            let at = e.location().map(|l| format!("line {}: ", l.line())).unwrap_or_default();
            bad_input(format!("{shown}: {at}{e}"))
        })?;
        if m.format != FORMAT_VERSION {
            return Err(bad_input(format!(
                "{shown}: format {} is not {FORMAT_VERSION}, written by another mace version",
                m.format
            )));
        }
        for map in &m.maps {
            map.config
                .validate()
                .map_err(|e| bad_input(format!("{shown}: map `{}`: {e}", map.name)))?;
        }
        Ok(m)
    }

    /// The trials of this directory in canonical order (map, seed, strategy): its shard's,
    /// or every trial of the run when `whole`.
    pub fn trial_keys(&self, whole: bool) -> Vec<TrialKey> {
        let seeds: Vec<u64> = (self.seed_base..self.seed_base.saturating_add(self.seeds)).collect();
        mace_sim::trial_specs(self.maps.len(), &self.strategies, &seeds)
            .into_iter()
            .enumerate()
            .filter(|(pos, _)| whole || self.shard.is_none_or(|s| s.contains(*pos)))
            .map(|(_, spec)| TrialKey {
                map: self.maps[spec.map].name.clone(),
                strategy: spec.strategy,
                seed: spec.seed,
            })
            .collect()
    }

    /// The first difference between the run this manifest describes and `other`, ignoring
    /// the command line, the map arguments' spelling, the shard, the trial count and the
    /// merge sources (`log` is compared only when `with_log`). `None` when both describe the
    /// same set of trials with the same parameters.
    pub fn difference(&self, other: &Manifest, with_log: bool) -> Option<String> {
        let names = |m: &Manifest| m.maps.iter().map(|e| e.name.clone()).collect::<Vec<_>>();
        if names(self) != names(other) {
            return Some(format!("maps {:?} vs {:?}", names(self), names(other)));
        }
        for (a, b) in self.maps.iter().zip(&other.maps) {
            if (a.cells, a.resolution_m, &a.truth_fnv1a64)
                != (b.cells, b.resolution_m, &b.truth_fnv1a64)
            {
                return Some(format!("map `{}` has different cells", a.name));
            }
            if a.config != b.config {
                return Some(format!(
                    "map `{}` has a different config ({} vs {})",
                    a.name, a.config_source, b.config_source
                ));
            }
        }
        if (self.seed_base, self.seeds) != (other.seed_base, other.seeds) {
            return Some(format!(
                "seeds {}..{} vs {}..{}",
                self.seed_base,
                self.seed_base + self.seeds,
                other.seed_base,
                other.seed_base + other.seeds
            ));
        }
        if self.strategies != other.strategies {
            let list = |s: &[Strategy]| s.iter().map(|s| s.name()).collect::<Vec<_>>().join(",");
            return Some(format!(
                "strategies {} vs {}",
                list(&self.strategies),
                list(&other.strategies)
            ));
        }
        if with_log && self.log != other.log {
            return Some(format!("--log {} vs {}", self.log.name(), other.log.name()));
        }
        None
    }
}

/// FNV-1a (64 bit) over the grid's size, resolution, origin and cells: a cheap check that
/// a map file has not changed between a run and its resume. Not a cryptographic hash.
pub fn fingerprint(truth: &TruthGrid) -> String {
    let g = truth.geometry();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(&g.width().to_le_bytes());
    eat(&g.height().to_le_bytes());
    eat(&g.resolution_m().to_bits().to_le_bytes());
    for o in g.origin_m() {
        eat(&o.to_bits().to_le_bytes());
    }
    for &c in truth.cells() {
        eat(&[u8::from(c == Truth::Free)]);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "x", "1/", "/2", "1/0", "-1/3", "1/2/3"] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains(&format!("`{bad}`")), "{e}");
        }
        let shards: Vec<Shard> = (1..=3).map(|k| Shard { index: k, count: 3 }).collect();
        for pos in 0..10 {
            assert_eq!(shards.iter().filter(|s| s.contains(pos)).count(), 1, "{pos}");
        }
        assert!(shards[0].contains(0) && shards[0].contains(3) && shards[2].contains(8));
    }

    #[test]
    fn manifest_round_trips_and_differences_are_named() {
        let truth = mace_core::formats::ascii::parse("...\n.#.\n").unwrap().truth;
        let m = Manifest {
            format: FORMAT_VERSION,
            command: "mace run --map x.txt".into(),
            maps: vec![MapEntry {
                name: "x".into(),
                spec: "x.txt".into(),
                source: "ASCII map x.txt".into(),
                cells: [3, 2],
                resolution_m: 1.0,
                truth_fnv1a64: fingerprint(&truth),
                config_source: "defaults scaled to the map size + --set team_size=2".into(),
                config_layers: vec![
                    ConfigLayer {
                        source: "defaults scaled to the map size".into(),
                        fields: vec![],
                    },
                    ConfigLayer {
                        source: "--set team_size=2".into(),
                        fields: vec!["team_size".into()],
                    },
                ],
                config: SimConfig { team_size: 2, ..SimConfig::scaled_for([3.0, 2.0], 1.0) },
            }],
            seed_base: 0,
            seeds: 2,
            strategies: Strategy::ALL.to_vec(),
            log: LogDetail::Full,
            shard: Some(Shard { index: 1, count: 2 }),
            trials: 3,
            merged_from: vec![],
        };
        let keys: Vec<u64> = m.trial_keys(false).iter().map(|k| k.seed).collect();
        // Six trials (seed 0 and 1 × three strategies); shard 1/2 holds positions 0, 2, 4.
        assert_eq!(keys, [0, 0, 1]);
        assert_eq!(m.trial_keys(false)[1].strategy, Strategy::Opportunistic);
        assert_eq!(m.trial_keys(true).len(), 6);
        let back: Manifest = serde_yaml::from_str(&m.to_yaml()).unwrap();
        assert_eq!(back, m);
        let mut other = m.clone();
        other.shard = None;
        other.command = "something else".into();
        assert_eq!(m.difference(&other, true), None);
        other.maps[0].config.team_size = 5;
        assert!(m.difference(&other, true).unwrap().contains("different config"));
        let mut other = m.clone();
        other.log = LogDetail::None;
        assert!(m.difference(&other, true).unwrap().contains("--log full vs none"));
        assert_eq!(m.difference(&other, false), None);
        let flipped = mace_core::formats::ascii::parse("...\n..#\n").unwrap().truth;
        assert_ne!(fingerprint(&flipped), fingerprint(&truth));
    }
}
