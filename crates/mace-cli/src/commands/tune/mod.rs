//! `mace tune`: the tuning protocol of docs/tuning.md as a command, for any map `mace run`
//! takes. A grid over MACE's window parameters `windows.interval_steps` (`Δc`),
//! `windows.lookahead_steps` (`δ`) and `windows.missed_limit` (`grid.rs`) runs on tuning
//! seeds (100–119 by default, never the reported 0–99 unless asked), in two stages: a screen
//! on the first 10 seeds, then a refinement around its choice on all 20. The rule
//! (`select.rs`) picks the lowest mean finish among configurations in which the strategy is
//! active. It writes a directory:
//!
//! | file          | what                                                               |
//! |---------------|--------------------------------------------------------------------|
//! | `tune.yaml`   | the maps, configs, seeds, stages and grid (`--resume` checks them)  |
//! | `trials.csv`  | one row per trial, appended as each ends (`--resume` reads it)       |
//! | `tuning.csv`  | one row per configuration, with the marks of the rule               |
//! | `tuning.md`   | the same as Markdown tables, chosen values first                    |
//! | `tuned.yaml`  | the chosen `windows:` overlay (`tuned-<map>-<strategy>.yaml` for several) |
//!
//! Trials run on rayon through `mace run`'s trial runner and progress display; a trial is
//! determined by its map, config, strategy and seed, so a configuration two stages share
//! runs its common seeds once, and the results do not depend on the thread count.

pub mod files;
pub mod grid;
pub mod report;
pub mod select;

use crate::commands::run::{self, PlanMap, RunPlan, manifest::LogDetail, progress};
use crate::configload;
use crate::error::bad_input;
use anyhow::Context as _;
use files::{Marks, TrialAppender, TrialId, TuneManifest, TuneMap};
use grid::{Axes, Fraction, Lookahead, Point};
use mace_sim::{Strategy, TrialSpec};
use rayon::prelude::*;
use select::{Choice, Outcome, Row};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The reported experiment's seeds, which tuning must not touch: `0 .. REPORTED_SEEDS_END`.
pub const REPORTED_SEEDS_END: u64 = 100;
/// Default first tuning seed.
pub const DEFAULT_SEED_BASE: u64 = 100;
/// Default seeds of the last stage.
pub const DEFAULT_SEEDS: u64 = 20;
/// Default seeds of stage 1 in a two-stage tune.
pub const DEFAULT_SCREEN_SEEDS: u64 = 10;
/// Exit status of a tune that completed but chose nothing for some map and strategy (no
/// active configuration).
pub const EXIT_NOTHING_CHOSEN: u8 = 3;

/// Arguments of `mace tune`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Maps, comma-separated: shipped names (`mace maps`) or files (.map, .yaml, .txt), as
    /// `mace run --map` takes them.
    #[arg(long, value_delimiter = ',', value_name = "NAME|PATH", required = true)]
    pub map: Vec<String>,
    /// Output directory (created; must be absent or empty unless --resume).
    #[arg(long, value_name = "DIR", required = true)]
    pub out: PathBuf,
    /// Strategies to tune, comma-separated: `mace` or MACE variants (`mace-*`); each is
    /// tuned on its own and gets its own choice [default: mace].
    #[arg(long, value_name = "LIST")]
    pub strategy: Option<String>,
    /// Config laid over every map's own config, as for `mace run` [default: none].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Set one config field, after --config, as for `mace run`. Repeatable.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,
    /// Seeds of the last stage: `seed_base .. seed_base + N` [default: 20].
    #[arg(long, value_name = "N", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub seeds: Option<u64>,
    /// First tuning seed; the range may not overlap the reported seeds 0–99 unless
    /// --allow-reported-seeds [default: 100].
    #[arg(long, value_name = "S", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub seed_base: Option<u64>,
    /// Seeds of stage 1 in a two-stage tune, the first of the --seeds [default: 10].
    #[arg(long, value_name = "N", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub screen_seeds: Option<u64>,
    /// Tune on seeds that overlap the reported range 0–99 anyway (a warning is printed):
    /// values chosen on the seeds they are reported on flatter them.
    #[arg(long)]
    pub allow_reported_seeds: bool,
    /// 2: screen, then refine around the screen's choice; 1: the stage-1 grid only, on all
    /// --seeds [default: 2].
    #[arg(long, value_name = "1|2", value_parser = clap::value_parser!(u8).range(1..=2))]
    pub stages: Option<u8>,
    /// Stage 1's `Δc` values, steps, comma-separated [default: 1, 2, 3 × Δc0].
    #[arg(long, value_delimiter = ',', value_name = "STEPS", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub interval: Vec<u64>,
    /// Stage 1's `δ` as fractions of each `Δc`, comma-separated, in (0, 1] [default: 0.15,0.3].
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "FRACTIONS",
        conflicts_with = "lookahead",
        allow_negative_numbers = true
    )]
    pub lookahead_frac: Vec<String>,
    /// Stage 1's `δ` in steps, the same for every `Δc`, comma-separated (instead of
    /// --lookahead-frac; stage 2 refines the fraction `δ / Δc` of the choice).
    #[arg(long, value_delimiter = ',', value_name = "STEPS", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub lookahead: Vec<u64>,
    /// Stage 1's `missed_limit` values, comma-separated [default: 2,4].
    #[arg(long, value_delimiter = ',', value_name = "N", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub missed_limit: Vec<u64>,
    /// `Δc0`, the untuned `Δc` the default grid and stage 2's steps are multiples of
    /// [default: a --config/--set value of windows.interval_steps, else 150 steps scaled to
    /// the map's size — the maze's 150, not its shipped tuned 450].
    #[arg(long, value_name = "STEPS", value_parser = super::whole_number, allow_negative_numbers = true)]
    pub base_interval: Option<u64>,
    /// Do not run Opportunistic on the tuning seeds as the reference ("vs Opportunistic").
    #[arg(long)]
    pub no_reference: bool,
    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = super::whole_usize, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Continue the interrupted tune in --out (give its arguments again): trials already in
    /// trials.csv are not rerun.
    #[arg(long)]
    pub resume: bool,
    /// Also write the multi-map Markdown, with the explanation of the protocol, as
    /// DIR/tuning.md (`--docs docs` rewrites docs/tuning.md).
    #[arg(long, value_name = "DIR")]
    pub docs: Option<PathBuf>,
}

/// The strategies `--strategy` names, checked to be tunable.
///
/// # Errors
/// Bad input for an unknown name or a strategy without MACE windows.
pub fn parse_tuned_strategies(list: &str) -> anyhow::Result<Vec<Strategy>> {
    let strategies = run::parse_strategies(list)?;
    for s in &strategies {
        if !s.records_windows() || *s == Strategy::Rendezvous {
            return Err(bad_input(format!(
                "--strategy {}: `mace tune` tunes MACE's window parameters; give mace or a MACE \
                 variant (mace-anchor, mace-partner, mace-frontier, mace-cap, mace-adaptive)",
                s.name()
            )));
        }
    }
    Ok(strategies)
}

/// Stage 1's axes for a map whose `Δc0` is `base`: the flags' values, the defaults for the
/// axes not given.
///
/// # Errors
/// Bad input for a malformed fraction, a missed limit out of range or a grid that cannot
/// run (see [`Axes::points`]).
pub fn stage1_axes(args: &Args, base: u64) -> anyhow::Result<Axes> {
    let mut axes = Axes::stage1_default(base);
    if !args.interval.is_empty() {
        axes.intervals = args.interval.clone();
    }
    if !args.lookahead_frac.is_empty() {
        let fs: Vec<Fraction> = args
            .lookahead_frac
            .iter()
            .map(|t| Fraction::parse(t).map_err(|e| bad_input(format!("--lookahead-frac: {e}"))))
            .collect::<anyhow::Result<_>>()?;
        axes.lookahead = Lookahead::Fractions(fs);
    } else if !args.lookahead.is_empty() {
        axes.lookahead = Lookahead::Steps(args.lookahead.clone());
    }
    if !args.missed_limit.is_empty() {
        axes.missed_limits = args
            .missed_limit
            .iter()
            .map(|&v| {
                u32::try_from(v).map_err(|_| bad_input(format!("--missed-limit {v} is too large")))
            })
            .collect::<anyhow::Result<_>>()?;
    }
    axes.points().map_err(bad_input)?;
    Ok(axes)
}

/// `Δc0` of `map` and where it came from: `--base-interval`, else a `--config`/`--set`
/// value of `windows.interval_steps`, else `k` × 150 steps, the untuned reference scaled to
/// the map's size (`k` its scale; a shipped map's config holds the tuned value, and the
/// defaults of a map without a config the fit to the tuned maps).
fn base_interval(args: &Args, map: &PlanMap) -> (u64, String) {
    if let Some(b) = args.base_interval {
        return (b, "--base-interval".to_string());
    }
    let given = map
        .entry
        .config_layers
        .iter()
        .skip(1)
        .any(|l| l.fields.iter().any(|f| f == "windows.interval_steps" || f == "windows"));
    if given {
        return (map.entry.config.windows.interval_steps, "the --config/--set value".to_string());
    }
    use mace_sim::config::{REFERENCE_INTERVAL_STEPS, map_scale};
    let k = map_scale(map.truth.geometry().extent_m());
    let scaled = ((REFERENCE_INTERVAL_STEPS as f64 * k).round() as u64).max(1);
    (scaled, "150 steps scaled to the map size".to_string())
}

/// The point the map's config itself has (the reference's trial key).
fn config_point(config: &mace_sim::SimConfig) -> Point {
    let w = &config.windows;
    Point {
        interval_steps: w.interval_steps,
        lookahead_steps: w.lookahead_steps,
        missed_limit: w.missed_limit,
        fraction: Fraction::between(w.lookahead_steps, w.interval_steps),
    }
}

/// One trial to run: map index, the window parameters, strategy, seed.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Job {
    map: usize,
    strategy: Strategy,
    point: Point,
    seed: u64,
}

/// Everything the tune needs while it runs.
struct Tune<'a> {
    maps: &'a [PlanMap],
    dir: &'a Path,
    threads: usize,
    done: BTreeMap<TrialId, Outcome>,
    appender: TrialAppender,
}

impl Tune<'_> {
    fn id(&self, job: &Job) -> TrialId {
        TrialId::new(&self.maps[job.map].entry.name, job.strategy, &job.point, job.seed)
    }

    /// Runs the jobs whose trials are not done yet, appending each to `trials.csv`.
    fn run_jobs(&mut self, jobs: &[Job], what: &str) -> anyhow::Result<()> {
        let mut todo: Vec<Job> =
            jobs.iter().filter(|j| !self.done.contains_key(&self.id(j))).cloned().collect();
        todo.sort();
        todo.dedup();
        let _ = writeln!(
            std::io::stderr(),
            "{what}: {} to run ({} done before)",
            super::plural(todo.len(), "trial"),
            jobs.len() - todo.len()
        );
        if todo.is_empty() {
            return Ok(());
        }
        // One plan "map" per configuration: the map with the job's window parameters.
        let mut configs: Vec<PlanMap> = Vec::new();
        let mut index: BTreeMap<(usize, Point, bool), usize> = BTreeMap::new();
        let mut specs = Vec::with_capacity(todo.len());
        for job in &todo {
            let reference = job.strategy == Strategy::Opportunistic;
            let k = *index.entry((job.map, job.point, reference)).or_insert_with(|| {
                let mut m = self.maps[job.map].clone();
                if !reference {
                    let w = &mut m.entry.config.windows;
                    w.interval_steps = job.point.interval_steps;
                    w.lookahead_steps = job.point.lookahead_steps;
                    w.missed_limit = job.point.missed_limit;
                    m.entry.name = format!("{} {}", m.entry.name, job.point);
                }
                configs.push(m);
                configs.len() - 1
            });
            specs.push(TrialSpec { map: k, strategy: job.strategy, seed: job.seed });
        }
        for c in &configs {
            c.entry.config.validate().map_err(|e| bad_input(format!("{}: {e}", c.entry.name)))?;
        }
        let plan = RunPlan {
            maps: configs,
            strategies: Vec::new(),
            seed_base: 0,
            seeds: 0,
            log: LogDetail::None,
            shard: None,
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .context("cannot start the worker threads")?;
        let progress = progress::Progress::new(&plan, &specs, self.threads);
        let stop = AtomicBool::new(false);
        let ids: Vec<TrialId> = todo.iter().map(|j| self.id(j)).collect();
        let appender = Mutex::new(&mut self.appender);
        let dir = self.dir;
        let results: Vec<anyhow::Result<Outcome>> = std::thread::scope(|scope| {
            scope.spawn(|| progress.watch(&stop, |_| None));
            let _stop_watch = progress::StopOnDrop(&stop);
            pool.install(|| {
                specs
                    .par_iter()
                    .enumerate()
                    .with_max_len(1)
                    .map(|(k, spec)| {
                        let slot = progress.begin(k);
                        let record = run::run_trial(&plan, dir, spec, slot)?;
                        let c = &record.row.comm;
                        let outcome = Outcome {
                            finished: record.row.finished,
                            steps: record.row.steps,
                            windows_scheduled: u64::from(c.windows_scheduled),
                            windows_attended: u64::from(c.windows_attended),
                            windows_successful: u64::from(c.windows_successful),
                            forced_rendezvous: u64::from(c.forced_rendezvous),
                        };
                        appender
                            .lock()
                            .map_err(|_| anyhow::anyhow!("a trial panicked"))?
                            .append(&ids[k], &outcome)?;
                        progress.trial_done(k, slot, &record);
                        Ok(outcome)
                    })
                    .collect()
            })
        });
        progress.finish();
        for (id, result) in ids.into_iter().zip(results) {
            self.done.insert(id, result?);
        }
        Ok(())
    }

    /// The outcomes of `point` for `strategy` on map `map` over `seeds`.
    fn outcomes(
        &self,
        map: usize,
        strategy: Strategy,
        point: &Point,
        seeds: &[u64],
    ) -> Vec<Outcome> {
        seeds
            .iter()
            .filter_map(|&s| {
                self.done
                    .get(&TrialId::new(&self.maps[map].entry.name, strategy, point, s))
                    .copied()
            })
            .collect()
    }

    /// Opportunistic's mean finish on map `map` over `seeds`.
    fn reference_mean(&self, map: usize, seeds: &[u64]) -> Option<f64> {
        let point = config_point(&self.maps[map].entry.config);
        let o = self.outcomes(map, Strategy::Opportunistic, &point, seeds);
        (o.len() == seeds.len() && !o.is_empty())
            .then(|| o.iter().map(|x| x.steps as f64).sum::<f64>() / o.len() as f64)
    }

    /// The rows of one stage.
    #[allow(clippy::too_many_arguments)]
    fn rows(
        &self,
        map: usize,
        strategy: Strategy,
        stage: u8,
        seed_base: u64,
        seeds: &[u64],
        points: &[Point],
        reference: bool,
    ) -> Vec<Row> {
        let m = &self.maps[map];
        let opp = if reference { self.reference_mean(map, seeds) } else { None };
        points
            .iter()
            .map(|p| {
                let o = self.outcomes(map, strategy, p, seeds);
                Row::from_outcomes(
                    &m.entry.name,
                    strategy,
                    stage,
                    seed_base,
                    *p,
                    m.entry.config.team_size,
                    &o,
                    opp,
                )
            })
            .collect()
    }
}

/// Fails unless `dir` is absent or empty (or, for a clear message, names `--resume` when it
/// holds a tune).
fn check_out_is_free(dir: &Path) -> anyhow::Result<()> {
    if dir.join(files::MANIFEST_FILE).exists() {
        return Err(bad_input(format!(
            "--out {} already holds a tune ({}); add --resume to continue it, or choose another \
             --out",
            dir.display(),
            files::MANIFEST_FILE
        )));
    }
    run::check_out_is_free(dir, run::OutHint::Fresh)
}

/// Runs `mace tune`.
///
/// # Errors
/// Bad input (exit 2) for wrong arguments, maps, configs, grids or `--out`; internal
/// failure when a file cannot be written or a trial fails (the finished trials stay in
/// `trials.csv`, and `--resume` continues).
pub fn run(args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    run_with(args, out, &run::command_line())
}

/// Runs `mace tune` with `args`; `command` is what `tune.yaml` records.
///
/// # Errors
/// As [`run`].
pub fn run_with(args: &Args, out: &mut dyn Write, command: &str) -> anyhow::Result<ExitCode> {
    let threads = match args.threads {
        Some(0) => return Err(bad_input("--threads must be at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let strategies = parse_tuned_strategies(args.strategy.as_deref().unwrap_or("mace"))?;
    let stages = args.stages.unwrap_or(2);
    let seeds = args.seeds.unwrap_or(DEFAULT_SEEDS);
    let seed_base = args.seed_base.unwrap_or(DEFAULT_SEED_BASE);
    let screen_seeds = if stages == 2 {
        args.screen_seeds.unwrap_or(DEFAULT_SCREEN_SEEDS.min(seeds))
    } else {
        seeds
    };
    if seeds == 0 {
        return Err(bad_input("--seeds must be at least 1"));
    }
    if stages == 2 && !(1..=seeds).contains(&screen_seeds) {
        return Err(bad_input(format!(
            "--screen-seeds {screen_seeds}: stage 1 runs the first 1 to --seeds ({seeds}) seeds"
        )));
    }
    if stages == 1 && args.screen_seeds.is_some() {
        return Err(bad_input("--screen-seeds is for two stages; --stages 1 runs all --seeds"));
    }
    let Some(seed_end) = seed_base.checked_add(seeds) else {
        return Err(bad_input(format!("--seed-base {seed_base} + --seeds {seeds} overflows")));
    };
    if seed_base < REPORTED_SEEDS_END {
        let overlap = format!(
            "tuning seeds {} overlap the reported seeds 0–{}",
            report::seed_range(seed_base, seeds),
            REPORTED_SEEDS_END - 1
        );
        if !args.allow_reported_seeds {
            return Err(bad_input(format!(
                "{overlap}: values tuned on the seeds they are reported on flatter them; give \
                 --seed-base {REPORTED_SEEDS_END} or more (default {DEFAULT_SEED_BASE}), or \
                 --allow-reported-seeds to tune on them anyway"
            )));
        }
        let _ = writeln!(
            std::io::stderr(),
            "warning: {overlap} (--allow-reported-seeds): do not report results on these seeds \
             with these values"
        );
    }
    let overrides = configload::Overrides { file: args.config.clone(), sets: args.set.clone() };
    let maps = run::load_maps(&args.map, |m| configload::resolve_with(m, &overrides))?;
    let mut tune_maps = Vec::new();
    for m in &maps {
        let (base, source) = base_interval(args, m);
        if base == 0 {
            return Err(bad_input("--base-interval must be at least 1"));
        }
        let stage1 = stage1_axes(args, base)?;
        tune_maps.push(TuneMap {
            map: m.entry.clone(),
            base_interval_steps: base,
            base_interval_source: source,
            stage1,
        });
    }
    let manifest = TuneManifest {
        format: files::FORMAT_VERSION,
        command: command.to_string(),
        maps: tune_maps,
        strategies: strategies.clone(),
        seed_base,
        seeds,
        screen_seeds,
        stages,
        reference: !args.no_reference,
    };
    let dir = &args.out;
    let mut manifest = manifest;
    let done = if args.resume {
        let theirs = TuneManifest::read(dir)?;
        if let Some(field) = manifest.difference(&theirs) {
            return Err(bad_input(format!(
                "--resume: `{field}` differs from the tune in {} ({}, made by `{}`); give the \
                 same arguments again",
                dir.display(),
                files::MANIFEST_FILE,
                theirs.command
            )));
        }
        // The reports name the command that made the directory.
        manifest.command = theirs.command;
        files::read_trials(dir)?
    } else {
        check_out_is_free(dir)?;
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create", dir.display()))?;
        run::csv_out::write_text_atomically(&dir.join(files::MANIFEST_FILE), &manifest.to_yaml())?;
        BTreeMap::new()
    };
    if args.resume {
        let _ = writeln!(
            std::io::stderr(),
            "resuming {}: {} already in {}",
            dir.display(),
            super::plural(done.len(), "trial"),
            files::TRIALS_FILE
        );
    }
    let appender = TrialAppender::start(dir, &done)?;
    let mut tune = Tune { maps: &maps, dir, threads, done, appender };
    let started = Instant::now();

    let all_seeds: Vec<u64> = (seed_base..seed_end).collect();
    let screen: Vec<u64> = all_seeds[..screen_seeds as usize].to_vec();
    for (m, t) in maps.iter().zip(&manifest.maps) {
        for line in run::describe_map(m) {
            let _ = writeln!(std::io::stderr(), "{line}");
        }
        let _ = writeln!(
            std::io::stderr(),
            "{}: Δc0 {} steps ({}); stage 1: {} on seeds {}",
            t.map.name,
            t.base_interval_steps,
            t.base_interval_source,
            super::plural(t.stage1.points().map_or(0, |p| p.len()), "configuration"),
            report::seed_range(seed_base, screen.len() as u64)
        );
    }

    // Stage 1, with the reference on every tuning seed.
    let mut jobs = Vec::new();
    if manifest.reference {
        for (k, m) in maps.iter().enumerate() {
            let point = config_point(&m.entry.config);
            for &seed in &all_seeds {
                jobs.push(Job { map: k, strategy: Strategy::Opportunistic, point, seed });
            }
        }
    }
    let stage1_points: Vec<Vec<Point>> = manifest
        .maps
        .iter()
        .map(|t| t.stage1.points().map_err(bad_input))
        .collect::<anyhow::Result<_>>()?;
    for (k, points) in stage1_points.iter().enumerate() {
        for &strategy in &strategies {
            for &point in points {
                for &seed in &screen {
                    jobs.push(Job { map: k, strategy, point, seed });
                }
            }
        }
    }
    let stage1_name = if stages == 2 { "stage 1 of 2" } else { "stage 1 of 1" };
    tune.run_jobs(&jobs, stage1_name)?;

    // Per map and strategy: stage 1's rows and choice, stage 2's points.
    struct Tuned {
        map: usize,
        strategy: Strategy,
        stage1: Vec<Row>,
        stage2: Vec<Row>,
        centre: Option<usize>,
    }
    let mut tuned = Vec::new();
    let mut jobs = Vec::new();
    let mut stage2_points = Vec::new();
    for (k, points) in stage1_points.iter().enumerate() {
        for &strategy in &strategies {
            let rows = tune.rows(k, strategy, 1, seed_base, &screen, points, manifest.reference);
            let centre = if stages == 2 { choose_index(&rows) } else { None };
            let points2 = match centre {
                Some(c) => Axes::stage2(&rows[c].point, manifest.maps[k].base_interval_steps)
                    .points()
                    .map_err(bad_input)?,
                None => Vec::new(),
            };
            for &point in &points2 {
                for &seed in &all_seeds {
                    jobs.push(Job { map: k, strategy, point, seed });
                }
            }
            stage2_points.push(points2);
            tuned.push(Tuned { map: k, strategy, stage1: rows, stage2: Vec::new(), centre });
        }
    }
    if stages == 2 {
        tune.run_jobs(&jobs, "stage 2 of 2")?;
        for (t, points) in tuned.iter_mut().zip(&stage2_points) {
            t.stage2 =
                tune.rows(t.map, t.strategy, 2, seed_base, &all_seeds, points, manifest.reference);
        }
    }

    // The choices and the files.
    let mut rows: Vec<(Row, Marks)> = Vec::new();
    let mut outcomes = Vec::new();
    let mut tuned_files = Vec::new();
    for t in &tuned {
        let last = if stages == 2 { &t.stage2 } else { &t.stage1 };
        let choice = if stages == 2 && t.centre.is_none() {
            Choice::NoneActive(None)
        } else {
            select::choose(last)
        };
        for (k, r) in t.stage1.iter().enumerate() {
            let marks = Marks {
                stage2_centre: t.centre == Some(k),
                chosen: stages == 1 && choice.chosen() == Some(k),
            };
            rows.push((r.clone(), marks));
        }
        for (k, r) in t.stage2.iter().enumerate() {
            rows.push((
                r.clone(),
                Marks { stage2_centre: false, chosen: choice.chosen() == Some(k) },
            ));
        }
        let entry = &maps[t.map].entry;
        let (chosen, note, file) = match choice {
            Choice::Chosen(k) => {
                let row = last[k].clone();
                let name = files::tuned_name(&entry.name, t.strategy, maps.len(), strategies.len());
                let path = dir.join(&name);
                let seeds_text = report::seed_range(row.seed_base, row.seeds);
                tuned_files
                    .push((path.clone(), files::tuned_yaml(&row, entry, &path, &seeds_text)));
                (Some(row), None, Some(name))
            }
            Choice::NoneActive(lowest) => {
                let stage_rows = if stages == 2 && t.centre.is_none() { &t.stage1 } else { last };
                let stage = if stages == 2 && t.centre.is_none() { 1 } else { stages };
                let lowest = match lowest.or_else(|| choose_lowest(stage_rows)) {
                    Some(k) => {
                        let r = &stage_rows[k];
                        format!(
                            "; the lowest mean, {} steps at Δc {} δ {} missed_limit {}, had {:.1} \
                             windows attended per trial",
                            crate::stats::fmt_steps(r.mean_finish()),
                            r.point.interval_steps,
                            r.point.lookahead_steps,
                            r.point.missed_limit,
                            r.attended_per_trial()
                        )
                    }
                    None => String::new(),
                };
                let note = format!(
                    "no configuration of stage {stage} was active (at least {} windows attended \
                     per trial){lowest}. Try longer lookaheads or lower missed limits \
                     (--lookahead-frac, --missed-limit), or shorter intervals (--interval)",
                    entry.config.team_size
                );
                (None, Some(note), None)
            }
        };
        outcomes.push(report::Outcome {
            map: entry.name.clone(),
            strategy: t.strategy,
            chosen,
            note,
            file,
        });
    }
    // trials.csv in canonical order (the appends came in completion order).
    let text = files::trials_text(tune.done.iter())?;
    run::csv_out::write_text_atomically(&dir.join(files::TRIALS_FILE), &text)?;
    run::csv_out::write_text_atomically(&dir.join(files::TUNING_CSV), &files::tuning_csv(&rows)?)?;
    let md = report::markdown(&manifest, &rows, &outcomes, report::Page::Report);
    run::csv_out::write_text_atomically(&dir.join("tuning.md"), &md)?;
    for (path, text) in &tuned_files {
        run::csv_out::write_text_atomically(path, text)?;
    }
    if let Some(docs) = &args.docs {
        std::fs::create_dir_all(docs)
            .with_context(|| format!("{}: cannot create", docs.display()))?;
        let md = report::markdown(&manifest, &rows, &outcomes, report::Page::Docs);
        run::csv_out::write_text_atomically(&docs.join("tuning.md"), &md)?;
    }

    print_summary(out, &outcomes, dir, &maps)?;
    writeln!(
        out,
        "tuned in {:.1} s on {}; results in {}",
        started.elapsed().as_secs_f64(),
        super::plural(threads, "thread"),
        dir.display()
    )?;
    if outcomes.iter().any(|o| o.chosen.is_none()) {
        let _ = writeln!(
            std::io::stderr(),
            "warning: nothing chosen for {}: no active configuration (see {})",
            outcomes
                .iter()
                .filter(|o| o.chosen.is_none())
                .map(|o| format!("{} {}", o.map, o.strategy.name()))
                .collect::<Vec<_>>()
                .join(", "),
            dir.join("tuning.md").display()
        );
        return Ok(ExitCode::from(EXIT_NOTHING_CHOSEN));
    }
    Ok(ExitCode::SUCCESS)
}

/// The chosen row's index, if any.
fn choose_index(rows: &[Row]) -> Option<usize> {
    select::choose(rows).chosen()
}

/// The lowest-mean row's index, active or not.
fn choose_lowest(rows: &[Row]) -> Option<usize> {
    match select::choose(rows) {
        Choice::NoneActive(k) => k,
        Choice::Chosen(_) => None,
    }
}

/// The choices on stdout, one line per map and strategy.
fn print_summary(
    out: &mut dyn Write,
    outcomes: &[report::Outcome],
    dir: &Path,
    maps: &[PlanMap],
) -> anyhow::Result<()> {
    for o in outcomes {
        match &o.chosen {
            Some(r) => {
                let vs = r
                    .vs_opportunistic_pct()
                    .map(|v| format!(", {} vs Opportunistic", crate::stats::fmt_pct(v)))
                    .unwrap_or_default();
                let spec = maps
                    .iter()
                    .find(|m| m.entry.name == o.map)
                    .map_or(o.map.clone(), |m| m.entry.spec.clone());
                let file = dir.join(o.file.as_deref().unwrap_or("tuned.yaml"));
                writeln!(
                    out,
                    "{} {}: Δc {} δ {} missed_limit {} (stage {}, seeds {}: mean finish {}, {:.1} \
                     windows attended per trial{vs}); use: mace run --map {} --config {}",
                    o.map,
                    o.strategy.name(),
                    r.point.interval_steps,
                    r.point.lookahead_steps,
                    r.point.missed_limit,
                    r.stage,
                    report::seed_range(r.seed_base, r.seeds),
                    crate::stats::fmt_steps(r.mean_finish()),
                    r.attended_per_trial(),
                    spec,
                    file.display()
                )?;
            }
            None => writeln!(
                out,
                "{} {}: nothing chosen: {}",
                o.map,
                o.strategy.name(),
                o.note.as_deref().unwrap_or("no active configuration")
            )?,
        }
    }
    Ok(())
}
