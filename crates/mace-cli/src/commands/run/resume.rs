//! `mace run --resume`: rebuilds the plan of an interrupted run directory from its
//! `run.yaml`, checks the command's parameters against it (each one given must match, each
//! one left out is taken from the file), and reads back the trials `summary.csv` already
//! holds with their `progress.csv` and `windows.csv` rows (a truncated last line is
//! ignored), so only the missing trials run. It writes
//! nothing; the caller rewrites the CSVs without the partial lines before appending.

use super::csv_out::{self, TrialKey, TrialRecord};
use super::manifest::Manifest;
use super::{Args, PlanMap, RunPlan, load_maps, parse_shard, parse_strategies};
use crate::configload;
use crate::error::bad_input;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The plan, the directory and the trials already done (by key).
///
/// # Errors
/// Bad input when `--out` is missing or holds no run, a given parameter differs from the
/// run's, a map file changed, or the CSVs hold rows that are not part of the run.
pub fn prepare(args: &Args) -> anyhow::Result<(RunPlan, PathBuf, BTreeMap<TrialKey, TrialRecord>)> {
    let Some(dir) = args.out.clone() else {
        return Err(bad_input("--resume needs --out DIR, the run directory to complete"));
    };
    let manifest = Manifest::read(&dir)?;
    let shown = dir.display();
    let mismatch = |what: String, theirs: String| {
        bad_input(format!(
            "--resume: {what} does not match the run in {shown} ({theirs}); give the run's own \
             parameters or leave them out"
        ))
    };
    if let Some(seeds) = args.seeds
        && seeds != manifest.seeds
    {
        return Err(mismatch(format!("--seeds {seeds}"), format!("--seeds {}", manifest.seeds)));
    }
    if let Some(base) = args.seed_base
        && base != manifest.seed_base
    {
        return Err(mismatch(
            format!("--seed-base {base}"),
            format!("--seed-base {}", manifest.seed_base),
        ));
    }
    if let Some(list) = &args.strategy {
        let given = parse_strategies(list)?;
        if given != manifest.strategies {
            let names: Vec<&str> = manifest.strategies.iter().map(|s| s.name()).collect();
            return Err(mismatch(
                format!("--strategy {list}"),
                format!("--strategy {}", names.join(",")),
            ));
        }
    }
    if let Some(log) = args.log
        && log != manifest.log
    {
        return Err(mismatch(
            format!("--log {}", log.name()),
            format!("--log {}", manifest.log.name()),
        ));
    }
    if let Some(text) = &args.shard {
        let given = parse_shard(text)?;
        if Some(given) != manifest.shard {
            let theirs =
                manifest.shard.map_or("no --shard".to_string(), |s| format!("--shard {s}"));
            return Err(mismatch(format!("--shard {given}"), theirs));
        }
    }

    // The maps: the ones named on the command line, or the run's own; either way they must be
    // the run's maps, cell for cell, and their configs the run's.
    let specs: Vec<String> = if args.map.is_empty() {
        manifest.maps.iter().map(|m| m.spec.clone()).collect()
    } else {
        args.map.clone()
    };
    let recorded = |name: &str| manifest.maps.iter().find(|m| m.name == name);
    let maps: Vec<PlanMap> =
        load_maps(&specs, |loaded| match (args.overrides(), recorded(&loaded.name)) {
            (o, Some(entry)) if o.is_empty() => Ok(configload::Resolved {
                config: entry.config.clone(),
                source: entry.config_source.clone(),
                layers: entry.config_layers.clone(),
            }),
            (o, _) => configload::resolve_with(loaded, &o),
        })?;
    let names: Vec<&str> = maps.iter().map(|m| m.entry.name.as_str()).collect();
    let theirs: Vec<&str> = manifest.maps.iter().map(|m| m.name.as_str()).collect();
    if names != theirs {
        return Err(mismatch(
            format!("--map {}", specs.join(",")),
            format!("maps {}", theirs.join(",")),
        ));
    }
    for (m, entry) in maps.iter().zip(&manifest.maps) {
        if m.entry.truth_fnv1a64 != entry.truth_fnv1a64 || m.entry.cells != entry.cells {
            return Err(bad_input(format!(
                "--resume: map `{}` ({}) is not the map the run in {shown} used: its cells changed",
                m.entry.name, m.entry.spec
            )));
        }
        if m.entry.config != entry.config {
            return Err(mismatch(
                format!("the config of map `{}` ({})", m.entry.name, m.entry.config_source),
                entry.config_source.clone(),
            ));
        }
    }
    // The run's own record of each map stays authoritative (its spelling and config source).
    let maps = maps
        .into_iter()
        .zip(&manifest.maps)
        .map(|(m, entry)| PlanMap { entry: entry.clone(), ..m })
        .collect();
    let plan = RunPlan {
        maps,
        strategies: manifest.strategies.clone(),
        seed_base: manifest.seed_base,
        seeds: manifest.seeds,
        log: manifest.log,
        shard: manifest.shard,
    };
    let keys: Vec<TrialKey> = plan.specs().iter().map(|s| plan.key(s)).collect();
    let done = read_done(&keys, &dir)?;
    Ok((plan, dir, done))
}

/// The complete trials in `dir`'s CSVs, which must all be among `expected`, with their
/// progress rows.
///
/// # Errors
/// Bad input for a row of a trial outside `expected`, a trial listed twice, or a malformed
/// complete row.
pub fn read_done(
    expected: &[TrialKey],
    dir: &std::path::Path,
) -> anyhow::Result<BTreeMap<TrialKey, TrialRecord>> {
    let expected: std::collections::BTreeSet<&TrialKey> = expected.iter().collect();
    let summary_path = dir.join(csv_out::SUMMARY_FILE);
    let shown = summary_path.display();
    let rows = csv_out::read_summary(dir).map_err(|e| bad_input(format!("{e:#}")))?;
    let mut done: BTreeMap<TrialKey, TrialRecord> = BTreeMap::new();
    for (line, row) in rows {
        if !expected.contains(&row.key) {
            return Err(bad_input(format!(
                "{shown}: line {line}: trial {} is not part of this run",
                row.key
            )));
        }
        if done.contains_key(&row.key) {
            return Err(bad_input(format!(
                "{shown}: line {line}: trial {} is listed twice",
                row.key
            )));
        }
        done.insert(
            row.key.clone(),
            TrialRecord { row, progress: Vec::new(), windows: Vec::new() },
        );
    }
    // Progress and window rows of trials without a summary row belong to trials that were
    // cut off.
    for (key, sample) in csv_out::read_progress(dir).map_err(|e| bad_input(format!("{e:#}")))? {
        if let Some(record) = done.get_mut(&key) {
            record.progress.push(sample);
        }
    }
    for (key, window) in csv_out::read_windows(dir).map_err(|e| bad_input(format!("{e:#}")))? {
        if let Some(record) = done.get_mut(&key) {
            record.windows.push(window);
        }
    }
    Ok(done)
}
