//! `mace run`: the tool's main job. Runs maps × strategies × seeds in parallel and writes a
//! run directory:
//!
//! | file                               | what                                                  |
//! |------------------------------------|-------------------------------------------------------|
//! | `run.yaml`                         | the resolved parameters and the command (`manifest`)  |
//! | `summary.csv`                      | one row per trial, appended as each trial ends        |
//! | `progress.csv`                     | coverage at step 0, every 10 steps and at the end     |
//! | `windows.csv`                      | one row per MACE window / Rendezvous meeting          |
//! | `aggregate.csv`                    | finish-step statistics per map and strategy           |
//! | `plots/{finish_steps,coverage}_<map>.{png,svg}` | the paper's Figs. 3 and 4 per map        |
//! | `trials/[<map>/]<strategy>-seed<k>.mcap` | one Foxglove log per trial (`--log`)            |
//!
//! At the end the CSVs are rewritten in canonical trial order (map, seed, strategy), so the
//! files do not depend on completion order or thread count. `--resume` completes an
//! interrupted directory (`resume.rs`); `--shard K/N` runs every N-th trial, and
//! `mace merge` (`merge.rs`) combines shard directories into what one run would have written.
//! The simulation itself is `mace_sim`; this module only orchestrates and writes files.

pub mod csv_out;
pub mod manifest;
pub mod merge;
mod observer;
pub mod progress;
pub mod report;
pub mod resume;

use crate::configload;
use crate::error::{BadInputExt as _, bad_input};
use crate::mapload;
use anyhow::Context as _;
use csv_out::{Appender, TrialKey, TrialRecord};
use mace_core::TruthGrid;
use mace_core::planning_graph::PlanningGraph;
use mace_sim::{Strategy, Trial, TrialSpec, trial_specs};
use manifest::{FORMAT_VERSION, LogDetail, MANIFEST_FILE, Manifest, MapEntry, Shard};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// Seeds per map and strategy when `--seeds` is not given.
pub const DEFAULT_SEEDS: u64 = 20;

/// Arguments of `mace run`. With `--resume`, every parameter left out is taken from the
/// directory's `run.yaml`, and every one given must match it.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Maps, comma-separated: shipped names (`mace maps`) or files (.map, .yaml, .txt)
    /// [required, unless --resume takes them from run.yaml].
    #[arg(long, value_delimiter = ',', value_name = "NAME|PATH")]
    pub map: Vec<String>,
    /// Seeds per map and strategy: `seed_base .. seed_base + N` [default: 20].
    #[arg(long, value_name = "N", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub seeds: Option<u64>,
    /// Strategies, comma-separated, or a set: `all` (the paper's three and the bounds
    /// perfect-comm and no-comm), `paper`, `bounds` [default: all].
    #[arg(long, value_name = "LIST", long_help = strategy_help())]
    pub strategy: Option<String>,
    /// Config laid over every map's own config (YAML, see docs/config.md): the fields it
    /// gives win, the others keep the map's values (the shipped map's configs/<name>.yaml, or
    /// the defaults scaled to the map's size) [default: none].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Set one config field, after --config: `--set windows.interval_steps=300`. Repeatable;
    /// the value is read as YAML [default: none].
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,
    /// Run every map at cells of this size, metres, after --config and --set (the config
    /// field `cell_size_m`): a coarse cell is blocked when any fine cell it covers is, which
    /// can close narrow passages (a warning says when the free areas change). Not finer than
    /// a map's own resolution [default: the map's own].
    #[arg(long, value_name = "METRES")]
    pub cell_size: Option<f64>,
    /// Plan exactly at any resolution: no planning radius and gains on the map's own cells
    /// (the fields `exploration.plan_radius_m` and `gain_cell_m` set to 0 after --config and
    /// --set). Maps finer than 1 m use both approximations by default; on 1 m maps it changes
    /// nothing unless a config set them.
    #[arg(long)]
    pub exact: bool,
    /// Output directory [default: runs/<map>[+<map>…]-<YYYYmmdd-HHMMSS> (UTC)].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = super::whole_usize, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// First seed [default: 0].
    #[arg(long, value_name = "S", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub seed_base: Option<u64>,
    /// MCAP trial logs: none, summary (poses, links, events, metrics) or full [default: full].
    #[arg(long, value_enum, value_name = "DETAIL", ignore_case = true)]
    pub log: Option<LogDetail>,
    /// Run only shard K of N: the trials at positions K-1, K-1+N, … in canonical order.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Complete the interrupted run in --out: run only the trials missing from summary.csv.
    #[arg(long)]
    pub resume: bool,
}

impl Args {
    /// `--config` and `--set`, the layers over each map's own config.
    pub fn overrides(&self) -> configload::Overrides {
        let mut sets = self.set.clone();
        if let Some(c) = self.cell_size {
            sets.push(format!("cell_size_m={c}"));
        }
        if self.exact {
            sets.push("exploration.plan_radius_m=0".to_owned());
            sets.push("gain_cell_m=0".to_owned());
        }
        configload::Overrides { file: self.config.clone(), sets }
    }
}

/// One map of a run, ready to simulate.
#[derive(Debug, Clone)]
pub struct PlanMap {
    /// What `run.yaml` records about it (name, fingerprint, config).
    pub entry: MapEntry,
    /// The ground truth.
    pub truth: TruthGrid,
    /// Its largest free component (start cells are drawn from it).
    pub component: Vec<u32>,
}

/// Everything a run directory holds the trials of.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// The maps, in canonical order.
    pub maps: Vec<PlanMap>,
    /// The strategies, in canonical order (registry order).
    pub strategies: Vec<Strategy>,
    /// First seed.
    pub seed_base: u64,
    /// Number of seeds.
    pub seeds: u64,
    /// MCAP detail.
    pub log: LogDetail,
    /// The shard, if any.
    pub shard: Option<Shard>,
}

impl RunPlan {
    /// The trials of this directory (its shard, or all), in canonical order.
    pub fn specs(&self) -> Vec<TrialSpec> {
        let seeds: Vec<u64> = (self.seed_base..self.seed_base + self.seeds).collect();
        let all = trial_specs(self.maps.len(), &self.strategies, &seeds);
        all.into_iter()
            .enumerate()
            .filter(|(pos, _)| self.shard.is_none_or(|s| s.contains(*pos)))
            .map(|(_, spec)| spec)
            .collect()
    }

    /// The key of `spec`.
    pub fn key(&self, spec: &TrialSpec) -> TrialKey {
        TrialKey {
            map: self.maps[spec.map].entry.name.clone(),
            strategy: spec.strategy,
            seed: spec.seed,
        }
    }

    /// The map names, in order.
    pub fn map_names(&self) -> Vec<String> {
        self.maps.iter().map(|m| m.entry.name.clone()).collect()
    }

    /// The manifest of this plan, made by `command`.
    pub fn manifest(&self, command: String) -> Manifest {
        Manifest {
            format: FORMAT_VERSION,
            command,
            maps: self.maps.iter().map(|m| m.entry.clone()).collect(),
            seed_base: self.seed_base,
            seeds: self.seeds,
            strategies: self.strategies.clone(),
            log: self.log,
            shard: self.shard,
            trials: self.specs().len(),
            merged_from: Vec::new(),
        }
    }

    /// Where the MCAP log of `spec` goes inside the run directory `dir`: `trials/` for a
    /// single map, `trials/<map>/` for several.
    pub fn log_path(&self, dir: &Path, spec: &TrialSpec) -> PathBuf {
        let mut p = dir.join("trials");
        if self.maps.len() > 1 {
            p.push(&self.maps[spec.map].entry.name);
        }
        p.join(format!("{}-seed{}.mcap", spec.strategy.name(), spec.seed))
    }
}

/// `--strategy`'s long help: every registered strategy with its description.
fn strategy_help() -> String {
    let mut help = String::from(
        "Strategies, comma-separated: any registered name below, or a set: `all` (the \
         paper's three, mace, rendezvous and opportunistic, and the two reference conditions \
         perfect-comm and no-comm that bound what communication is worth), `paper` (the \
         three) or `bounds` (the two) [default: all]. Trials and reports follow the order \
         below, however the list is typed.\n",
    );
    for s in Strategy::registered() {
        help.push_str(&format!("\n  {:<15} {}", s.name(), s.description()));
    }
    help
}

/// The strategies of a run without `--strategy` (and of `--strategy all`): the paper's
/// three, then the two reference conditions that bound what communication is worth.
pub const DEFAULT_STRATEGIES: [Strategy; 5] = [
    Strategy::Mace,
    Strategy::Rendezvous,
    Strategy::Opportunistic,
    Strategy::PerfectComm,
    Strategy::NoComm,
];

/// The named sets `--strategy` takes beside strategy names.
const STRATEGY_SETS: [(&str, &[Strategy]); 3] = [
    (Strategy::SET_NAMES[0], &DEFAULT_STRATEGIES),
    (Strategy::SET_NAMES[1], &Strategy::ALL),
    (Strategy::SET_NAMES[2], &Strategy::BOUNDS),
];

/// Parses `--strategy`: a comma-separated list of registered names and named sets (`all`:
/// [`DEFAULT_STRATEGIES`]; `paper`: the paper's three, [`Strategy::ALL`]; `bounds`:
/// perfect-comm and no-comm), returned deduplicated in registry order (the canonical order,
/// however the list was typed).
///
/// # Errors
/// Bad input for an unknown name or an empty list.
pub fn parse_strategies(list: &str) -> anyhow::Result<Vec<Strategy>> {
    let mut picked = Vec::new();
    for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        match STRATEGY_SETS.iter().find(|(set, _)| set.eq_ignore_ascii_case(name)) {
            Some((_, set)) => picked.extend_from_slice(set),
            None => picked.push(name.parse::<Strategy>().bad_input(|| "--strategy")?),
        }
    }
    if picked.is_empty() {
        return Err(bad_input("--strategy: empty list (give names, `all`, `paper` or `bounds`)"));
    }
    picked.sort_unstable();
    picked.dedup();
    Ok(picked)
}

/// Parses `--shard`.
///
/// # Errors
/// Bad input unless it reads `K/N` with `1 <= K <= N`.
pub fn parse_shard(text: &str) -> anyhow::Result<Shard> {
    text.parse::<Shard>().map_err(bad_input)
}

/// What to suggest when `--out` already holds a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutHint {
    /// `mace run`: `--resume` completes that run.
    Resume,
    /// `mace merge`: only another directory helps.
    Fresh,
}

/// Fails unless `dir` is absent or an empty directory: a run never writes into a directory
/// that holds something else, so nothing there is overwritten.
///
/// # Errors
/// Bad input saying what is in the way.
pub fn check_out_is_free(dir: &Path, hint: OutHint) -> anyhow::Result<()> {
    let shown = dir.display();
    match std::fs::read_dir(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(_) if dir.exists() => {
            Err(bad_input(format!("--out {shown}: exists and is not a directory")))
        }
        Err(e) => Err(bad_input(format!("--out {shown}: cannot read: {e}"))),
        Ok(mut entries) => {
            if dir.join(MANIFEST_FILE).exists() {
                let advice = match hint {
                    OutHint::Resume => "add --resume to complete it, or choose another --out",
                    OutHint::Fresh => "choose another --out",
                };
                Err(bad_input(format!(
                    "--out {shown} already holds a run ({MANIFEST_FILE}); {advice}"
                )))
            } else if entries.next().is_some() {
                Err(bad_input(format!("--out {shown} is not empty; choose another --out")))
            } else {
                Ok(())
            }
        }
    }
}

/// The command line of this process, shell-quoted, starting with `mace`.
pub fn command_line() -> String {
    let mut words = vec!["mace".to_string()];
    words.extend(std::env::args_os().skip(1).map(|a| shell_quote(&a.to_string_lossy())));
    words.join(" ")
}

/// `word` as a POSIX shell reads it back: unchanged when it has only safe characters, else
/// in single quotes.
fn shell_quote(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_-./,:=+@%".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// `YYYYmmdd-HHMMSS` in UTC for `secs` seconds after the Unix epoch (civil-from-days, the
/// proleptic Gregorian calendar).
fn utc_stamp(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}{month:02}{day:02}-{:02}{:02}{:02}", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// `runs/<map>[+<map>…]-<stamp>[-shardKofN]`.
fn default_out(names: &[String], shard: Option<Shard>) -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let shard = shard.map(|s| format!("-shard{}of{}", s.index, s.count)).unwrap_or_default();
    PathBuf::from("runs").join(format!("{}-{}{shard}", names.join("+"), utc_stamp(secs)))
}

/// Loads `--map` specs and records each in a [`PlanMap`] with its config.
///
/// # Errors
/// Bad input for an unloadable map, two maps of one name, or a map with no free cell.
pub fn load_maps(
    specs: &[String],
    config_of: impl Fn(&mapload::LoadedMap) -> anyhow::Result<configload::Resolved>,
) -> anyhow::Result<Vec<PlanMap>> {
    let mut maps: Vec<PlanMap> = Vec::new();
    for spec in specs {
        let loaded = mapload::load(spec)?;
        if let Some(first) = maps.iter().find(|m| m.entry.name == loaded.name) {
            let same = first.entry.spec == *spec
                || matches!(loaded.source, mapload::MapSource::Shipped)
                    && first.entry.source == loaded.source.describe();
            return Err(bad_input(if same {
                format!("--map names `{spec}` twice; give each map once")
            } else {
                format!(
                    "--map: `{}` and `{spec}` are both named `{}` (outputs are named after the \
                     file name without extension); rename or copy one of the files",
                    first.entry.spec, loaded.name
                )
            }));
        }
        let mut loaded = loaded;
        let mut resolved = config_of(&loaded)?;
        let cell = resolved.config.cell_size_m;
        let native = loaded.truth.geometry().resolution_m();
        if cell > 0.0 && (cell - native).abs() > native * 1e-9 {
            resample(&mut loaded, cell)?;
            // The map's own config follows the new resolution (scaled defaults).
            resolved = config_of(&loaded)?;
        }
        let component = mace_sim::metrics::largest_component(&loaded.truth);
        if component.is_empty() {
            return Err(bad_input(format!("map `{spec}` has no free cell to start from")));
        }
        let g = *loaded.truth.geometry();
        maps.push(PlanMap {
            entry: MapEntry {
                name: loaded.name.clone(),
                spec: spec.clone(),
                source: loaded.source.describe(),
                cells: [g.width(), g.height()],
                resolution_m: g.resolution_m(),
                truth_fnv1a64: manifest::fingerprint(&loaded.truth),
                config_source: resolved.source,
                config_layers: resolved.layers,
                config: resolved.config,
            },
            truth: loaded.truth,
            component,
        });
    }
    Ok(maps)
}

/// Replaces `loaded.truth` by its resampling to `cell_size_m` ([`mace_core::resample`]),
/// recorded in its source, with a warning on stderr when the number of free areas changed.
///
/// # Errors
/// Bad input when the cell size is finer than the map.
fn resample(loaded: &mut mapload::LoadedMap, cell_size_m: f64) -> anyhow::Result<()> {
    let g = *loaded.truth.geometry();
    let coarse = mace_core::resample::coarsen(&loaded.truth, cell_size_m).map_err(|_| {
        bad_input(format!(
            "map `{}`: cell size {cell_size_m} m is finer than the map's own {} m; it can only \
             be coarser",
            loaded.name,
            g.resolution_m()
        ))
    })?;
    let before = loaded.truth.free_components().1;
    let after = coarse.free_components().1;
    let c = *coarse.geometry();
    let mut note = format!(
        "resampled from {} x {} cells of {} m to {} x {} cells of {cell_size_m} m, {} -> {}",
        g.width(),
        g.height(),
        g.resolution_m(),
        c.width(),
        c.height(),
        super::plural(before, "free area"),
        super::plural(after, "free area"),
    );
    if before != after {
        let _ = writeln!(
            std::io::stderr(),
            "{}: warning: at {cell_size_m} m per cell the map has {} instead of {}: \
             passages narrower than about two cells closed or split (a coarse cell is \
             blocked when any of its fine cells is)",
            loaded.name,
            super::plural(after, "free area"),
            before
        );
        note.push_str(" (changed)");
    }
    loaded.source = mapload::MapSource::Resampled {
        from: Box::new(std::mem::replace(&mut loaded.source, mapload::MapSource::Shipped)),
        note,
    };
    loaded.truth = coarse;
    Ok(())
}

/// A fresh run: the plan from the arguments and a new directory holding its `run.yaml`,
/// which records `command` as the command that made it.
fn start_fresh(args: &Args, command: String) -> anyhow::Result<(RunPlan, PathBuf)> {
    if args.map.is_empty() {
        return Err(bad_input("--map is required (or --resume --out DIR to complete a run)"));
    }
    let strategies = parse_strategies(args.strategy.as_deref().unwrap_or("all"))?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let seeds = args.seeds.unwrap_or(DEFAULT_SEEDS);
    let seed_base = args.seed_base.unwrap_or(0);
    check_seeds(seed_base, seeds)?;
    let overrides = args.overrides();
    let maps = load_maps(&args.map, |m| configload::resolve_with(m, &overrides))?;
    let plan = RunPlan {
        maps,
        strategies,
        seed_base,
        seeds,
        log: args.log.unwrap_or(LogDetail::Full),
        shard,
    };
    let dir = args.out.clone().unwrap_or_else(|| default_out(&plan.map_names(), shard));
    check_out_is_free(&dir, OutHint::Resume)?;
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let manifest = plan.manifest(command);
    csv_out::write_text_atomically(&dir.join(MANIFEST_FILE), &manifest.to_yaml())?;
    Ok((plan, dir))
}

/// What `mace run` says about a map before its trials: size, resolution, where the config
/// came from and the values that shape a run, then — when the planning lattice alone splits
/// the true map's free space — a note that `G_move` bridges it.
pub(crate) fn describe_map(m: &PlanMap) -> Vec<String> {
    let e = &m.entry;
    let c = &e.config;
    let res = e.resolution_m;
    let comm = match c.comm {
        mace_core::comm::CommModel::LineOfSight { range_m } => {
            format!("line of sight within {range_m} m")
        }
        mace_core::comm::CommModel::Disk { range_m } => format!("disk of {range_m} m"),
        mace_core::comm::CommModel::Attenuation { .. } => {
            format!("attenuation, reach up to {:.0} m", c.comm.max_range_m())
        }
    };
    let spacing_cells = ((c.windows.graph_spacing_m / res).round() as u32).max(1);
    let mut lines = vec![format!(
        "{}: {} x {} cells of {res} m; config {}; {} robots, LiDAR {} m, comm {comm}, Δc {} \
         steps, δ {} steps, graph spacing {} m ({}), at most {}",
        e.name,
        e.cells[0],
        e.cells[1],
        e.config_source,
        c.team_size,
        c.lidar_range_m,
        c.windows.interval_steps,
        c.windows.lookahead_steps,
        c.windows.graph_spacing_m,
        super::plural(spacing_cells as usize, "cell"),
        super::plural(c.max_steps as usize, "step"),
    )];
    let free = |i: usize| m.truth.at(i) == mace_core::Truth::Free;
    let graph = PlanningGraph::build(m.truth.geometry(), free, spacing_cells);
    let b = graph.bridging();
    if b.was_needed() {
        let mut added = Vec::new();
        if b.bridge_edges > 0 {
            added.push(format!(
                "{} through passages narrower than the spacing",
                super::plural(b.bridge_edges, "bridge edge")
            ));
        }
        if b.added_vertices > 0 {
            added.push(format!(
                "{} in areas no lattice vertex reaches",
                super::plural_as(b.added_vertices, "vertex", "vertices")
            ));
        }
        lines.push(format!(
            "{}: note: on its own the {} m planning lattice has {} for {}; G_move adds {} \
             (`mace analyze --map {}` shows the graph)",
            e.name,
            c.windows.graph_spacing_m,
            super::plural(b.lattice_components, "piece"),
            super::plural(b.components, "free area"),
            added.join(" and "),
            shell_quote(&e.spec)
        ));
    }
    lines
}

/// Fails for zero seeds or a seed range past `u64::MAX`.
fn check_seeds(seed_base: u64, seeds: u64) -> anyhow::Result<()> {
    if seeds == 0 {
        return Err(bad_input("--seeds must be at least 1"));
    }
    if seed_base.checked_add(seeds).is_none() {
        return Err(bad_input(format!("--seed-base {seed_base} + --seeds {seeds} overflows")));
    }
    Ok(())
}

/// Runs one trial, writing its log when the plan asks for one and publishing its steps to
/// `slot` for the progress display.
pub(crate) fn run_trial(
    plan: &RunPlan,
    dir: &Path,
    spec: &TrialSpec,
    slot: Option<&progress::Slot>,
) -> anyhow::Result<TrialRecord> {
    let m = &plan.maps[spec.map];
    let key = plan.key(spec);
    let start = mace_sim::trial::start_cell_in(&m.truth, &m.component, spec.seed)
        .with_context(|| format!("{key}: no start cell"))?;
    let cfg = &m.entry.config;
    let trial = Trial::new(&m.entry.name, &m.truth, start, cfg, spec.strategy, spec.seed)
        .with_context(|| format!("{key}: cannot set up the trial"))?;
    let result = if plan.log == LogDetail::None {
        trial.run(&mut progress::TickObserver::new(slot, &mut ()))
    } else {
        let path = plan.log_path(dir, spec);
        let mut log = observer::McapObserver::create(
            &path,
            cfg.team_size,
            m.truth.geometry(),
            cfg.step_duration_s,
            plan.log,
        )?;
        let result = trial.run(&mut progress::TickObserver::new(slot, &mut log));
        log.finish()?;
        result
    };
    Ok(TrialRecord::from_result(&result))
}

/// How [`run_with`] was called: what `run.yaml` records as the command, and whether the
/// run handles Ctrl-C and SIGTERM itself.
#[derive(Debug, Clone)]
pub struct Caller {
    /// The command `run.yaml` records (`mace run …` as typed, or its equivalent).
    pub command: String,
    /// Install the interruption handler: the binary does (an interrupted run reports what
    /// it kept and exits 130); a host process with signal handling of its own, such as the
    /// Python interpreter, does not.
    pub handle_interrupts: bool,
}

/// Runs `mace run` from the command line.
///
/// # Errors
/// As [`run_with`].
pub fn run(args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    run_with(args, out, &Caller { command: command_line(), handle_interrupts: true })
}

/// Runs `mace run` with `args`, the finish tables written to `out`, progress to stderr.
///
/// # Errors
/// Bad input (exit 2) for wrong arguments, maps, configs or `--out`; internal failure when
/// a file cannot be written or a trial fails (the finished trials stay in `summary.csv`,
/// and `--resume` completes the run).
pub fn run_with(args: &Args, out: &mut dyn Write, caller: &Caller) -> anyhow::Result<ExitCode> {
    let threads = match args.threads {
        Some(0) => return Err(bad_input("--threads must be at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    if caller.handle_interrupts {
        progress::interrupt::install();
    }
    let (plan, dir, done) = if args.resume {
        resume::prepare(args)?
    } else {
        let (plan, dir) = start_fresh(args, caller.command.clone())?;
        (plan, dir, BTreeMap::new())
    };
    for m in &plan.maps {
        for line in describe_map(m) {
            let _ = writeln!(std::io::stderr(), "{line}");
        }
    }
    let specs = plan.specs();
    let done_in_order: Vec<&TrialRecord> =
        specs.iter().filter_map(|s| done.get(&plan.key(s))).collect();
    let mut appender =
        Appender::start(&dir, &done_in_order, csv_out::has_windows(&plan.strategies))?;
    let todo: Vec<TrialSpec> =
        specs.iter().filter(|s| !done.contains_key(&plan.key(s))).copied().collect();
    if plan.log != LogDetail::None {
        for spec in &todo {
            let log_dir = plan.log_path(&dir, spec);
            let log_dir = log_dir.parent().unwrap_or(&dir);
            std::fs::create_dir_all(log_dir)
                .with_context(|| format!("{}: cannot create", log_dir.display()))?;
        }
    }
    if args.resume {
        let _ = writeln!(
            std::io::stderr(),
            "resuming {}: {} of {} done, {} to run",
            dir.display(),
            done.len(),
            super::plural(specs.len(), "trial"),
            todo.len()
        );
    }

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let progress = progress::Progress::new(&plan, &todo, threads);
    progress::interrupt::note(&dir, specs.len(), done.len());
    let appender_lock = Mutex::new(&mut appender);
    let started = Instant::now();
    let stop = AtomicBool::new(false);
    let partial_log = |k: usize| {
        (plan.log != LogDetail::None).then(|| {
            let mut name = plan.log_path(&dir, &todo[k]).into_os_string();
            name.push(".part");
            PathBuf::from(name)
        })
    };
    let results: Vec<anyhow::Result<TrialRecord>> = std::thread::scope(|scope| {
        scope.spawn(|| progress.watch(&stop, partial_log));
        // Stops the watcher however the trials end (a panic included), or the scope would
        // wait for it for ever.
        let _stop_watch = progress::StopOnDrop(&stop);
        pool.install(|| {
            todo.par_iter()
                .enumerate()
                .with_max_len(1)
                .map(|(k, spec)| {
                    let slot = progress.begin(k);
                    let record = run_trial(&plan, &dir, spec, slot)?;
                    // Appended, then no longer running, as one step for an interruption.
                    progress::interrupt::recording(|| {
                        let mut app = appender_lock
                            .lock()
                            .map_err(|_| anyhow::anyhow!("a trial panicked"))?;
                        app.append(&record)?;
                        progress.trial_done(k, slot, &record);
                        Ok(())
                    })?;
                    Ok(record)
                })
                .collect()
        })
    });
    progress.finish();
    let mut new = BTreeMap::new();
    for (spec, result) in todo.iter().zip(results) {
        new.insert(plan.key(spec), result?);
    }
    let all: Vec<&TrialRecord> = specs
        .iter()
        .map(|s| {
            let key = plan.key(s);
            done.get(&key).or_else(|| new.get(&key)).context("a trial result went missing")
        })
        .collect::<anyhow::Result<_>>()?;
    finish_outputs(&dir, &plan.map_names(), &plan.strategies, &all, out)?;
    progress::interrupt::clear();
    writeln!(
        out,
        "{} in {:.1} s on {}; results in {}",
        super::plural(todo.len(), "trial"),
        started.elapsed().as_secs_f64(),
        super::plural(threads, "thread"),
        dir.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

/// Writes the final CSVs in canonical order, `aggregate.csv` and the plots, and prints the
/// finish tables. `records` must be in canonical order.
///
/// # Errors
/// When a file cannot be written.
pub fn finish_outputs(
    dir: &Path,
    maps: &[String],
    strategies: &[Strategy],
    records: &[&TrialRecord],
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    csv_out::write_all(dir, records, csv_out::has_windows(strategies))?;
    let stats = report::finish_stats(maps, strategies, records);
    report::write_aggregate(dir, &stats)?;
    report::write_plots(dir, &stats, records)?;
    report::print_tables(out, &stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_stamps_by_hand() {
        assert_eq!(utc_stamp(0), "19700101-000000");
        // 2000-02-29 12:34:56 UTC, a leap day.
        assert_eq!(utc_stamp(951_827_696), "20000229-123456");
        // 2024-12-31 23:59:59 UTC.
        assert_eq!(utc_stamp(1_735_689_599), "20241231-235959");
    }

    #[test]
    fn strategies_come_back_in_canonical_order() {
        let s = parse_strategies("opportunistic, mace,mace").unwrap();
        assert_eq!(s, [Strategy::Mace, Strategy::Opportunistic]);
        assert_eq!(parse_strategies("ALL").unwrap(), DEFAULT_STRATEGIES);
        assert_eq!(parse_strategies("all,mace").unwrap(), DEFAULT_STRATEGIES);
        assert_eq!(parse_strategies("paper").unwrap(), Strategy::ALL);
        assert_eq!(parse_strategies("bounds,paper").unwrap(), DEFAULT_STRATEGIES);
        assert_eq!(
            parse_strategies("bounds, opportunistic").unwrap(),
            [Strategy::Opportunistic, Strategy::PerfectComm, Strategy::NoComm]
        );
        assert!(crate::error::is_bad_input(&parse_strategies("mace,nope").unwrap_err()));
        assert!(parse_strategies(",").is_err());
    }

    #[test]
    fn quoting_reads_back_in_a_shell() {
        assert_eq!(shell_quote("maze,urban"), "maze,urban");
        assert_eq!(shell_quote("my map.txt"), "'my map.txt'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }
}
