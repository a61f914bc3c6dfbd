//! Combining shard directories (`mace run --shard K/N`) into the outputs one unsharded run
//! would have written: checks that every directory comes from the same run (same maps, cells,
//! configs, seeds and strategies), that each is complete, that no trial appears twice and
//! that together they cover the run; then writes `run.yaml`, the CSVs in canonical order,
//! `aggregate.csv` and the plots. The MCAP logs stay in the shard directories.

use super::csv_out::{TrialKey, TrialRecord};
use super::manifest::{FORMAT_VERSION, Manifest};
use super::{OutHint, check_out_is_free, csv_out, finish_outputs, resume};
use crate::error::bad_input;
use anyhow::Context as _;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Merges `dirs` into `out_dir`, printing the finish tables to `out`.
///
/// # Errors
/// Bad input when a directory is not a run, belongs to another run, is incomplete, repeats
/// a trial, when the directories leave trials out, or when `out_dir` is not free; internal
/// failure when a file cannot be written.
pub fn merge(
    dirs: &[PathBuf],
    out_dir: &Path,
    command: String,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let Some(first_dir) = dirs.first() else {
        return Err(bad_input("mace merge: give at least one shard directory"));
    };
    check_out_is_free(out_dir, OutHint::Fresh)?;
    let manifests: Vec<Manifest> =
        dirs.iter().map(|d| Manifest::read(d)).collect::<anyhow::Result<_>>()?;
    let reference = &manifests[0];
    for (dir, m) in dirs.iter().zip(&manifests).skip(1) {
        if let Some(diff) = reference.difference(m, false) {
            return Err(bad_input(format!(
                "{} is not a shard of the same run as {}: {diff}",
                dir.display(),
                first_dir.display()
            )));
        }
    }
    let mut owner: BTreeMap<TrialKey, (usize, TrialRecord)> = BTreeMap::new();
    for (i, (dir, m)) in dirs.iter().zip(&manifests).enumerate() {
        let keys = m.trial_keys(false);
        let expected = keys.len();
        let done = resume::read_done(&keys, dir)?;
        if done.len() != expected {
            let which = m.shard.map_or("the run".to_string(), |s| format!("shard {s}"));
            return Err(bad_input(format!(
                "{} holds {} of the {expected} trials of {which}; complete it with `mace run \
                 --resume --out {}` first",
                dir.display(),
                done.len(),
                dir.display()
            )));
        }
        for (key, record) in done {
            if let Some((j, _)) = owner.get(&key) {
                return Err(bad_input(format!(
                    "trial {key} is in both {} and {}",
                    dirs[*j].display(),
                    dir.display()
                )));
            }
            owner.insert(key, (i, record));
        }
    }
    let all = reference.trial_keys(true);
    let missing: Vec<&TrialKey> = all.iter().filter(|k| !owner.contains_key(k)).collect();
    if let Some(example) = missing.first() {
        let count = reference.shard.map_or(1, |s| s.count);
        let present: Vec<u32> = manifests.iter().filter_map(|m| m.shard.map(|s| s.index)).collect();
        let absent: Vec<String> =
            (1..=count).filter(|k| !present.contains(k)).map(|k| format!("{k}/{count}")).collect();
        return Err(bad_input(format!(
            "the directories leave {} of the run out (e.g. {example}); missing shards: {}",
            crate::commands::plural(missing.len(), "trial"),
            if absent.is_empty() {
                "none (shard counts differ)".to_string()
            } else {
                absent.join(", ")
            }
        )));
    }
    let records: Vec<&TrialRecord> = all.iter().map(|k| &owner[k].1).collect();

    std::fs::create_dir_all(out_dir)
        .with_context(|| format!("{}: cannot create", out_dir.display()))?;
    let manifest = Manifest {
        format: FORMAT_VERSION,
        command,
        shard: None,
        trials: all.len(),
        merged_from: dirs.iter().map(|d| d.display().to_string()).collect(),
        ..reference.clone()
    };
    csv_out::write_text_atomically(
        &out_dir.join(super::manifest::MANIFEST_FILE),
        &manifest.to_yaml(),
    )?;
    let names: Vec<String> = reference.maps.iter().map(|m| m.name.clone()).collect();
    finish_outputs(out_dir, &names, &reference.strategies, &records, out)?;
    writeln!(
        out,
        "merged {} from {} into {}",
        crate::commands::plural(all.len(), "trial"),
        crate::commands::plural_as(dirs.len(), "directory", "directories"),
        out_dir.display()
    )?;
    Ok(())
}
