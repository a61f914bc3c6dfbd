//! The end-of-run outputs computed from the finished trials: `aggregate.csv` (finish-step
//! statistics per map and strategy, and each strategy's paired change against
//! Opportunistic), `comparisons.csv` (the paired change of every strategy against every
//! other), the same numbers on the terminal, and per map the finish-step, coverage and —
//! when the run directory has a `windows.csv` — window-outcome figures. Shared by
//! `mace run` and `mace merge`, so both give the same files for the same trials, and by
//! `mace experiment` for its report.
//!
//! Every change is "change in finish time; negative = faster" (A − B over B), paired by
//! seed; the statistics and their intervals are [`crate::stats::paired`]'s.

use super::csv_out::{SUMMARY_FILE, TrialRecord, write_atomically};
use super::manifest::Manifest;
use crate::plots::{
    self, COVERAGE_STEM, CoveragePlotInput, FINISH_STEM, FinishPlotInput, WINDOWS_STEM,
    WindowBarGroup, WindowPlotInput,
};
use crate::stats::paired::{self, CapturedShare, Change, PairedComparison, SIGN_CONVENTION};
use crate::stats::{self, CoverageBand, FinishStats};
use crate::windows_report::{self, ExploreByTrialGroup, StrategyWindows, WINDOWS_FILE, WindowRow};
use mace_sim::Strategy;
use std::io::Write;
use std::path::{Path, PathBuf};

/// File name of the aggregate table.
pub const AGGREGATE_FILE: &str = "aggregate.csv";
/// File name of the every-pair comparison table.
pub const COMPARISONS_FILE: &str = "comparisons.csv";
/// Folder of the figures inside a run directory.
pub const PLOTS_DIR: &str = "plots";

/// Columns of `aggregate.csv`, in order. The `*_vs_opportunistic*` columns are empty on
/// Opportunistic's own row and on maps without Opportunistic trials; interval ends are empty
/// with fewer than two paired seeds. The `captured_share*` columns (a fraction: 1 = as fast
/// as perfect communication, 0 = Opportunistic) are filled when the map has Opportunistic
/// and perfect-comm trials and perfect communication is clearly faster there, on every
/// other strategy's row (interval ends need 8 seeds).
pub const AGGREGATE_HEADER: [&str; 32] = [
    "map",
    "strategy",
    "trials",
    "finished",
    "mean_steps",
    "min_steps",
    "max_steps",
    "std_steps",
    "worst25_trials",
    "worst25_mean_steps",
    "worst25_min_steps",
    "pairs_vs_opportunistic",
    "mean_change_vs_opportunistic_steps",
    "mean_change_vs_opportunistic_pct",
    "mean_change_vs_opportunistic_ci_low_steps",
    "mean_change_vs_opportunistic_ci_high_steps",
    "mean_change_vs_opportunistic_ci_low_pct",
    "mean_change_vs_opportunistic_ci_high_pct",
    "wins_vs_opportunistic",
    "losses_vs_opportunistic",
    "ties_vs_opportunistic",
    "mean_verdict_vs_opportunistic",
    "worst25_change_vs_opportunistic_steps",
    "worst25_change_vs_opportunistic_pct",
    "worst25_change_vs_opportunistic_ci_low_steps",
    "worst25_change_vs_opportunistic_ci_high_steps",
    "worst25_change_vs_opportunistic_ci_low_pct",
    "worst25_change_vs_opportunistic_ci_high_pct",
    "worst25_verdict_vs_opportunistic",
    "captured_share",
    "captured_share_ci_low",
    "captured_share_ci_high",
];

/// Columns of `comparisons.csv`, in order: one row per map and ordered pair of distinct
/// strategies (`strategy` judged against `baseline`). The `captured_share*` columns are
/// `strategy`'s captured share, as in [`AGGREGATE_HEADER`], on the rows whose baseline is
/// Opportunistic.
pub const COMPARISONS_HEADER: [&str; 30] = [
    "map",
    "strategy",
    "baseline",
    "pairs",
    "only_strategy",
    "only_baseline",
    "strategy_mean_steps",
    "baseline_mean_steps",
    "mean_change_steps",
    "mean_change_pct",
    "mean_ci_low_steps",
    "mean_ci_high_steps",
    "mean_ci_low_pct",
    "mean_ci_high_pct",
    "wins",
    "losses",
    "ties",
    "mean_verdict",
    "strategy_worst25_mean_steps",
    "baseline_worst25_mean_steps",
    "worst25_change_steps",
    "worst25_change_pct",
    "worst25_ci_low_steps",
    "worst25_ci_high_steps",
    "worst25_ci_low_pct",
    "worst25_ci_high_pct",
    "worst25_verdict",
    "captured_share",
    "captured_share_ci_low",
    "captured_share_ci_high",
];

/// The label of a strategy in tables and figures.
pub fn label(s: Strategy) -> &'static str {
    s.label()
}

/// Finish statistics of one map, and the paired comparison of every ordered pair of its
/// strategies.
#[derive(Debug, Clone, PartialEq)]
pub struct MapStats {
    /// Map name.
    pub map: String,
    /// Per strategy present among the trials, in run order.
    pub strategies: Vec<(Strategy, FinishStats)>,
    /// `(A, B, A against B)` for every ordered pair of distinct strategies in
    /// `strategies` that share at least one seed, A in run order, then B.
    pub comparisons: Vec<(Strategy, Strategy, PairedComparison)>,
    /// Each strategy's captured share of the gain perfect communication gives over
    /// Opportunistic, in run order, when the map has trials of both (every strategy but
    /// those two).
    pub shares: Vec<(Strategy, CapturedShare)>,
}

impl MapStats {
    /// The paired comparison of `a` against the baseline `b`, when both have trials here.
    pub fn comparison(&self, a: Strategy, b: Strategy) -> Option<&PairedComparison> {
        self.comparisons.iter().find(|(x, y, _)| *x == a && *y == b).map(|(_, _, c)| c)
    }

    /// The captured share of `s`, when the map has it.
    pub fn share(&self, s: Strategy) -> Option<&CapturedShare> {
        self.shares.iter().find(|(x, _)| *x == s).map(|(_, c)| c)
    }

    /// Whether Opportunistic has trials on this map.
    fn has_opportunistic(&self) -> bool {
        self.strategies.iter().any(|(s, _)| *s == Strategy::Opportunistic)
    }
}

/// Statistics of `records` per map (in `maps` order) and strategy (in `strategies` order);
/// a map or strategy without trials is left out.
///
/// # Complexity
/// One bootstrap per ordered pair of strategies and map: `O(k² · R · n)` for `k`
/// strategies, `n` seeds and `R` = [`paired::BOOTSTRAP_RESAMPLES`].
pub fn finish_stats(
    maps: &[String],
    strategies: &[Strategy],
    records: &[&TrialRecord],
) -> Vec<MapStats> {
    maps.iter()
        .filter_map(|map| {
            let mut per = Vec::new();
            let mut seeds: Vec<(Strategy, Vec<(u64, f64)>)> = Vec::new();
            for &s in strategies {
                let mine: Vec<&&TrialRecord> = records
                    .iter()
                    .filter(|r| r.row.key.map == *map && r.row.key.strategy == s)
                    .collect();
                let trials: Vec<(f64, bool)> =
                    mine.iter().map(|r| (r.row.steps as f64, r.row.finished)).collect();
                if let Some(f) = FinishStats::from_trials(&trials) {
                    per.push((s, f));
                    seeds.push((
                        s,
                        mine.iter().map(|r| (r.row.key.seed, r.row.steps as f64)).collect(),
                    ));
                }
            }
            let mut comparisons = Vec::new();
            for (a, sa) in &seeds {
                for (b, sb) in &seeds {
                    if a == b {
                        continue;
                    }
                    if let Some(c) = paired::compare(sa, sb) {
                        comparisons.push((*a, *b, c));
                    }
                }
            }
            let of = |s: Strategy| seeds.iter().find(|(x, _)| *x == s).map(|(_, v)| v.as_slice());
            let mut shares = Vec::new();
            if let (Some(opp), Some(perfect)) =
                (of(Strategy::Opportunistic), of(Strategy::PerfectComm))
            {
                for (s, mine) in &seeds {
                    if [Strategy::Opportunistic, Strategy::PerfectComm].contains(s) {
                        continue;
                    }
                    if let Some(c) = paired::captured_share(mine, opp, perfect) {
                        shares.push((*s, c));
                    }
                }
            }
            (!per.is_empty()).then(|| MapStats {
                map: map.clone(),
                strategies: per,
                comparisons,
                shares,
            })
        })
        .collect()
}

/// A CSV number: shortest round-trip text, empty when not finite.
fn num(v: f64) -> String {
    if v.is_finite() { v.to_string() } else { String::new() }
}

/// The six CSV cells of one [`Change`]: steps, percent, interval in steps and in percent.
fn change_cells(c: &Change) -> [String; 6] {
    [
        num(c.steps),
        num(c.pct),
        num(c.ci_steps.0),
        num(c.ci_steps.1),
        num(c.ci_pct.0),
        num(c.ci_pct.1),
    ]
}

/// Writes `dir/aggregate.csv` and `dir/comparisons.csv` (each through a temporary file).
///
/// # Errors
/// When a file cannot be written; the error names it.
pub fn write_aggregate(dir: &Path, stats: &[MapStats]) -> anyhow::Result<()> {
    write_atomically(&dir.join(AGGREGATE_FILE), |w| {
        w.write_record(AGGREGATE_HEADER)?;
        for m in stats {
            for (s, f) in &m.strategies {
                let mut row = vec![
                    m.map.clone(),
                    s.name().to_string(),
                    f.n.to_string(),
                    f.n_finished.to_string(),
                    num(f.mean),
                    num(f.min),
                    num(f.max),
                    num(f.std),
                    f.worst25_n.to_string(),
                    num(f.worst25_mean),
                    num(f.worst25_min),
                ];
                let vs = (*s != Strategy::Opportunistic)
                    .then(|| m.comparison(*s, Strategy::Opportunistic))
                    .flatten();
                match vs {
                    Some(c) => {
                        row.push(c.pairs.to_string());
                        row.extend(change_cells(&c.mean));
                        row.extend([c.wins, c.losses, c.ties].map(|v| v.to_string()));
                        row.push(c.mean.verdict.as_str().to_string());
                        row.extend(change_cells(&c.worst25));
                        row.push(c.worst25.verdict.as_str().to_string());
                    }
                    None => row.resize(AGGREGATE_HEADER.len() - 3, String::new()),
                }
                row.extend(share_cells(m.share(*s)));
                w.write_record(&row)?;
            }
        }
        Ok(())
    })?;
    write_atomically(&dir.join(COMPARISONS_FILE), |w| {
        w.write_record(COMPARISONS_HEADER)?;
        for m in stats {
            for (a, b, c) in &m.comparisons {
                let mut row = vec![
                    m.map.clone(),
                    a.name().to_string(),
                    b.name().to_string(),
                    c.pairs.to_string(),
                    c.only_a.to_string(),
                    c.only_b.to_string(),
                    num(c.mean.a),
                    num(c.mean.b),
                ];
                row.extend(change_cells(&c.mean));
                row.extend([c.wins, c.losses, c.ties].map(|v| v.to_string()));
                row.push(c.mean.verdict.as_str().to_string());
                row.extend([num(c.worst25.a), num(c.worst25.b)]);
                row.extend(change_cells(&c.worst25));
                row.push(c.worst25.verdict.as_str().to_string());
                row.extend(share_cells(
                    (*b == Strategy::Opportunistic).then(|| m.share(*a)).flatten(),
                ));
                w.write_record(&row)?;
            }
        }
        Ok(())
    })
}

/// The three CSV cells of a captured share: the share and its interval, empty when there is
/// none (or it is not given).
fn share_cells(c: Option<&CapturedShare>) -> [String; 3] {
    c.map_or_else(Default::default, |c| [num(c.share), num(c.ci.0), num(c.ci.1)])
}

/// The comparison rows against Opportunistic of one map, for the terminal table (every
/// strategy but Opportunistic itself).
fn rows_vs_opportunistic(m: &MapStats) -> Vec<(String, PairedComparison)> {
    m.strategies
        .iter()
        .filter(|(s, _)| *s != Strategy::Opportunistic)
        .filter_map(|(s, _)| {
            m.comparison(*s, Strategy::Opportunistic).map(|c| (label(*s).to_string(), *c))
        })
        .collect()
}

/// The line above every comparison table: baseline, sign convention, pairing, intervals.
pub fn comparison_caption(baseline: &str) -> String {
    format!(
        "{SIGN_CONVENTION} (A − B over B, B = {baseline}), paired by seed; 95 % intervals: paired t \
         for the mean, paired bootstrap for the worst 25 %"
    )
}

/// Prints per map the finish table and, when the map has Opportunistic trials, every other
/// strategy's paired change against it (`stats::format_comparison_table`), with the sign
/// convention above it and a line for seeds that could not be paired.
///
/// # Errors
/// When `out` cannot be written.
pub fn print_tables(out: &mut dyn Write, stats: &[MapStats]) -> anyhow::Result<()> {
    for m in stats {
        let rows: Vec<(String, FinishStats)> =
            m.strategies.iter().map(|(s, f)| (label(*s).to_string(), *f)).collect();
        writeln!(
            out,
            "{} (finish step, {}):",
            m.map,
            crate::commands::plural(rows.iter().map(|(_, f)| f.n).sum::<usize>(), "trial")
        )?;
        write!(out, "{}", stats::format_finish_table(&rows))?;
        let vs = rows_vs_opportunistic(m);
        if m.has_opportunistic() && !vs.is_empty() {
            writeln!(out, "{}:", comparison_caption(label(Strategy::Opportunistic)))?;
            write!(out, "{}", stats::format_comparison_table(&vs))?;
            for (name, c) in &vs {
                if c.only_a + c.only_b > 0 {
                    writeln!(
                        out,
                        "  {name}: {} seeds paired; {} seeds only {name} has and {} only \
                         Opportunistic has are left out",
                        c.pairs, c.only_a, c.only_b
                    )?;
                }
            }
        }
        print_shares(out, m)?;
    }
    Ok(())
}

/// The line above every captured-share table: what the share is and how to read it.
pub const SHARE_CAPTION: &str = "captured share = (T_opportunistic − T_strategy) / \
    (T_opportunistic − T_perfect-comm), mean finish steps on the seeds all three share; 100 % = \
    as fast as perfect communication, 0 % = Opportunistic, below 0 = slower than \
    Opportunistic; 95 % interval: paired bootstrap over seeds";

/// Prints the map's captured shares, or why there are none, when it has Opportunistic and
/// perfect-comm trials.
fn print_shares(out: &mut dyn Write, m: &MapStats) -> anyhow::Result<()> {
    let Some(gain) = m.comparison(Strategy::PerfectComm, Strategy::Opportunistic) else {
        return Ok(());
    };
    writeln!(
        out,
        "Perfect communication against Opportunistic: {} {} ({}): {} steps on the mean to gain",
        stats::fmt_pct(gain.mean.pct),
        stats::fmt_pct_interval(gain.mean.ci_pct),
        gain.mean.verdict.as_str(),
        stats::fmt_steps(-gain.mean.steps),
    )?;
    if gain.mean.verdict != paired::Verdict::Faster {
        writeln!(out, "  not clearly faster than Opportunistic: no captured share is given")?;
        return Ok(());
    }
    let rows: Vec<(String, CapturedShare)> =
        m.shares.iter().map(|(s, c)| (label(*s).to_string(), *c)).collect();
    if !rows.is_empty() {
        writeln!(out, "{SHARE_CAPTION}:")?;
        write!(out, "{}", stats::format_share_table(&rows))?;
    }
    Ok(())
}

/// The map's `step_duration_s` from the run's manifest, when known.
fn step_s(manifest: Option<&Manifest>, map: &str) -> Option<f64> {
    manifest?.maps.iter().find(|m| m.name == map).map(|m| m.config.step_duration_s)
}

/// The window records of run directory `dir` and the exploration-leg sums of its
/// `summary.csv`: `None` when the directory has no `windows.csv` (a run without MACE or
/// Rendezvous trials, or one made before the file existed).
///
/// # Errors
/// When a file exists but cannot be read or parsed; the error names it.
pub fn read_window_data(dir: &Path) -> anyhow::Result<Option<WindowData>> {
    let path = dir.join(WINDOWS_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let rows = windows_report::read_windows(&path)?;
    let explore = windows_report::read_explore_legs(&dir.join(SUMMARY_FILE))?;
    Ok(Some(WindowData { rows, explore }))
}

/// What [`read_window_data`] read.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowData {
    /// Every row of `windows.csv`.
    pub rows: Vec<WindowRow>,
    /// Exploration legs per `(map, strategy name)`, when `summary.csv` has the columns.
    pub explore: Option<ExploreByTrialGroup>,
}

impl WindowData {
    /// Per strategy that has a row anywhere in the file (in `strategies` order), its
    /// summary on `map` over its trials there.
    pub fn summaries(
        &self,
        map: &str,
        strategies: &[Strategy],
        records: &[&TrialRecord],
    ) -> Vec<(Strategy, StrategyWindows)> {
        strategies
            .iter()
            .filter(|s| self.rows.iter().any(|r| r.strategy == s.name()))
            .map(|&s| {
                let rows: Vec<&WindowRow> =
                    self.rows.iter().filter(|r| r.map == map && r.strategy == s.name()).collect();
                let trials = records
                    .iter()
                    .filter(|r| r.row.key.map == map && r.row.key.strategy == s)
                    .count();
                let explore = self.explore.as_ref().map(|e| {
                    e.get(&(map.to_string(), s.name().to_string())).copied().unwrap_or_default()
                });
                (s, windows_report::summarise_strategy(&rows, trials, explore))
            })
            .collect()
    }
}

/// The window figure's input for one map: one bar group per strategy and kind (windows,
/// meetings) that it has.
pub fn window_plot_input(map: &str, summaries: &[(Strategy, StrategyWindows)]) -> WindowPlotInput {
    let mut groups = Vec::new();
    for (s, w) in summaries {
        for (meetings, what, cases) in [
            (false, "windows", ["none", "one", "both"]),
            (true, "meetings", ["none", "some", "all"]),
        ] {
            let counts = windows_report::figure_counts(w, meetings);
            // A strategy with no rows on this map still gets its (empty) window bars, so the
            // figures of all maps show the same groups.
            let counts = match counts {
                Some(c) => c,
                None if !meetings && w.rows() == 0 => [[0.0; 3]; 3],
                None => continue,
            };
            groups.push(WindowBarGroup {
                label: format!("{} {what}", label(*s)),
                strategy: label(*s).to_string(),
                case_labels: cases.map(String::from),
                per_trial: counts,
            });
        }
    }
    WindowPlotInput { map: map.to_string(), groups }
}

/// Writes `plots/finish_steps_<map>`, `plots/coverage_<map>` and, when `dir` holds a
/// `windows.csv`, `plots/windows_<map>` (PNG and SVG) for each map; returns the paths
/// written. Seconds per step come from the directory's `run.yaml`.
///
/// # Errors
/// When a figure cannot be drawn or written, or `windows.csv` cannot be read.
pub fn write_plots(
    dir: &Path,
    stats: &[MapStats],
    records: &[&TrialRecord],
) -> anyhow::Result<Vec<PathBuf>> {
    let manifest = Manifest::read(dir).ok();
    let windows = read_window_data(dir)?;
    let strategies = manifest.as_ref().map(|m| m.strategies.clone()).unwrap_or_else(|| {
        let mut seen: Vec<Strategy> = Vec::new();
        for (s, _) in stats.iter().flat_map(|m| &m.strategies) {
            if !seen.contains(s) {
                seen.push(*s);
            }
        }
        seen
    });
    let inputs = PlotInputs {
        manifest: manifest.as_ref(),
        strategies: &strategies,
        windows: windows.as_ref(),
    };
    write_plots_into(&dir.join(PLOTS_DIR), stats, records, &inputs)
}

/// What the figures need beyond the trials.
#[derive(Debug, Clone, Copy)]
pub struct PlotInputs<'a> {
    /// The run's manifest (for seconds per step), when known.
    pub manifest: Option<&'a Manifest>,
    /// The run's strategies, in order.
    pub strategies: &'a [Strategy],
    /// The window records, when the run has them.
    pub windows: Option<&'a WindowData>,
}

/// [`write_plots`] into any folder (`mace experiment` draws the report's figures this way).
///
/// # Errors
/// When a figure cannot be drawn or written.
pub fn write_plots_into(
    plots_dir: &Path,
    stats: &[MapStats],
    records: &[&TrialRecord],
    inputs: &PlotInputs<'_>,
) -> anyhow::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for m in stats {
        let step_s = step_s(inputs.manifest, &m.map);
        let finish = FinishPlotInput {
            map: m.map.clone(),
            strategies: m.strategies.iter().map(|(s, f)| (label(*s).to_string(), *f)).collect(),
            step_s,
        };
        written.extend(plots::write_plot(plots_dir, &format!("{FINISH_STEM}_{}", m.map), &finish)?);
        let series = m
            .strategies
            .iter()
            .map(|(s, _)| (label(*s).to_string(), coverage_band(records, &m.map, *s)))
            // A strategy whose trials have no samples (zero-step trials) has no curve.
            .filter(|(_, band)| !band.is_empty())
            .collect();
        let coverage = CoveragePlotInput { map: m.map.clone(), series, step_s };
        written.extend(plots::write_plot(
            plots_dir,
            &format!("{COVERAGE_STEM}_{}", m.map),
            &coverage,
        )?);
        if let Some(w) = inputs.windows {
            let summaries = w.summaries(&m.map, inputs.strategies, records);
            if !summaries.is_empty() {
                let input = window_plot_input(&m.map, &summaries);
                written.extend(plots::write_plot(
                    plots_dir,
                    &format!("{WINDOWS_STEM}_{}", m.map),
                    &input,
                )?);
            }
        }
    }
    Ok(written)
}

/// The coverage band of strategy `s` on `map` over `records`.
pub fn coverage_band(records: &[&TrialRecord], map: &str, s: Strategy) -> CoverageBand {
    let trials: Vec<Vec<(u64, f64, f64)>> = records
        .iter()
        .filter(|r| r.row.key.map == map && r.row.key.strategy == s)
        .map(|r| {
            r.progress.iter().map(|p| (p.step, f64::from(p.global), f64::from(p.shared))).collect()
        })
        .collect();
    CoverageBand::from_trials(&trials)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::commands::run::csv_out::{ProgressSample, TrialKey, TrialRow};

    /// A finished trial of `steps` steps with two coverage samples. The one place tests
    /// build a [`TrialRecord`] by hand.
    pub(crate) fn record(map: &str, strategy: Strategy, seed: u64, steps: u64) -> TrialRecord {
        TrialRecord {
            row: TrialRow {
                key: TrialKey { map: map.to_string(), strategy, seed },
                start: mace_core::Cell::new(1, 1),
                finished: true,
                steps,
                shared_coverage: 0.99,
                global_coverage: 1.0,
                distance_m: vec![1.0, 2.0, 3.0],
                comm: mace_sim::CommStats::default(),
                planner_s: 0.0,
                wall_s: 0.0,
            },
            progress: vec![
                ProgressSample { step: 0, global: 0.1, shared: 0.05 },
                ProgressSample { step: steps, global: 1.0, shared: 0.99 },
            ],
            windows: Vec::new(),
        }
    }

    /// Seeds 0..3 on `maze`: MACE 100 110 90 120, Rendezvous 130 120 125 140,
    /// Opportunistic 110 115 100 125 (the hand-computed example of `stats::paired`).
    pub(crate) fn records() -> Vec<TrialRecord> {
        let mut out = Vec::new();
        let steps = [[100, 130, 110], [110, 120, 115], [90, 125, 100], [120, 140, 125]];
        for (seed, row) in steps.iter().enumerate() {
            for (s, &n) in Strategy::ALL.iter().zip(row) {
                out.push(record("maze", *s, seed as u64, n));
            }
        }
        out
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mace-report-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn aggregate_and_comparisons_carry_the_paired_change() {
        let recs = records();
        let refs: Vec<&TrialRecord> = recs.iter().collect();
        let stats = finish_stats(&["maze".into()], &Strategy::ALL, &refs);
        assert_eq!(stats[0].comparisons.len(), 6, "every ordered pair");
        let dir = temp_dir("agg");
        write_aggregate(&dir, &stats).unwrap();
        let mut reader = csv::Reader::from_path(dir.join(AGGREGATE_FILE)).unwrap();
        let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(header, AGGREGATE_HEADER);
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        let col = |r: &csv::StringRecord, name: &str| {
            r[AGGREGATE_HEADER.iter().position(|h| *h == name).unwrap()].to_string()
        };
        let mace = &rows[0];
        assert_eq!(col(mace, "pairs_vs_opportunistic"), "4");
        assert_eq!(col(mace, "mean_change_vs_opportunistic_steps"), "-7.5");
        let lo: f64 = col(mace, "mean_change_vs_opportunistic_ci_low_steps").parse().unwrap();
        assert!((lo + 12.093460).abs() < 1e-5, "{lo}");
        assert_eq!(col(mace, "wins_vs_opportunistic"), "4");
        assert_eq!(col(mace, "mean_verdict_vs_opportunistic"), "faster");
        // Opportunistic's own row leaves the comparison empty.
        let opp = &rows[2];
        assert!(col(opp, "pairs_vs_opportunistic").is_empty());
        assert!(col(opp, "worst25_verdict_vs_opportunistic").is_empty());

        let mut reader = csv::Reader::from_path(dir.join(COMPARISONS_FILE)).unwrap();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        let pairs: Vec<(String, String)> =
            rows.iter().map(|r| (r[1].to_string(), r[2].to_string())).collect();
        assert_eq!(pairs[0], ("mace".to_string(), "rendezvous".to_string()));
        assert_eq!(pairs.len(), 6);
        let rv = rows.iter().find(|r| &r[1] == "rendezvous" && &r[2] == "mace").unwrap();
        // Rendezvous minus MACE: +30 +10 +35 +20 → mean +23.75; Rendezvous is slower.
        assert_eq!(&rv[8], "23.75");
        assert_eq!(&rv[17], "slower");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn captured_share_by_hand_in_csvs_and_terminal() {
        // `records()` plus perfect communication at 90 95 80 105: Opportunistic's mean is
        // 112.5, perfect communication's 92.5, so the gain is 20 steps. MACE (mean 105)
        // saves 7.5 of them, a share of 0.375; Rendezvous (128.75) loses 16.25, -0.8125.
        let mut recs = records();
        for (seed, steps) in [90, 95, 80, 105].into_iter().enumerate() {
            recs.push(record("maze", Strategy::PerfectComm, seed as u64, steps));
        }
        let refs: Vec<&TrialRecord> = recs.iter().collect();
        let strategies =
            [Strategy::Mace, Strategy::Rendezvous, Strategy::Opportunistic, Strategy::PerfectComm];
        let stats = finish_stats(&["maze".into()], &strategies, &refs);
        assert_eq!(stats[0].share(Strategy::Mace).unwrap().share, 0.375);
        assert_eq!(stats[0].share(Strategy::Rendezvous).unwrap().share, -0.8125);
        assert!(stats[0].share(Strategy::Opportunistic).is_none());
        assert!(stats[0].share(Strategy::PerfectComm).is_none());
        let dir = temp_dir("share");
        write_aggregate(&dir, &stats).unwrap();
        let mut reader = csv::Reader::from_path(dir.join(AGGREGATE_FILE)).unwrap();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        let at = |h: &[&str], name: &str| h.iter().position(|x| *x == name).unwrap();
        let share = at(&AGGREGATE_HEADER, "captured_share");
        assert_eq!(&rows[0][share], "0.375");
        assert_eq!(&rows[1][share], "-0.8125");
        assert_eq!(&rows[2][share], "", "Opportunistic has no share");
        let mut reader = csv::Reader::from_path(dir.join(COMPARISONS_FILE)).unwrap();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        let share = at(&COMPARISONS_HEADER, "captured_share");
        for r in &rows {
            let want = match (&r[1], &r[2]) {
                ("mace", "opportunistic") => "0.375",
                ("rendezvous", "opportunistic") => "-0.8125",
                _ => "",
            };
            assert_eq!(&r[share], want, "{r:?}");
        }
        let mut out = Vec::new();
        print_tables(&mut out, &stats).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("20 steps on the mean to gain"), "{text}");
        assert!(text.contains("captured share = (T_opportunistic"), "{text}");
        let line = |name: &str| {
            text.lines().find(|l| l.starts_with(name) && l.trim_end().ends_with('-')).unwrap()
        };
        assert!(line("MACE ").contains("38%"), "{text}");
        assert!(line("Rendezvous ").contains("-81%"), "{text}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn terminal_states_the_sign_and_flags_unpaired_seeds() {
        let mut recs = records();
        // Drop Opportunistic's seed 3: MACE is paired on seeds 0..2 only.
        recs.retain(|r| !(r.row.key.strategy == Strategy::Opportunistic && r.row.key.seed == 3));
        let refs: Vec<&TrialRecord> = recs.iter().collect();
        let stats = finish_stats(&["maze".into()], &Strategy::ALL, &refs);
        let mut out = Vec::new();
        print_tables(&mut out, &stats).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("change in finish time; negative = faster"), "{text}");
        assert!(text.contains("MACE: 3 seeds paired; 1 seeds only MACE has"), "{text}");
        let mace_line = text.lines().find(|l| l.starts_with("MACE ") && l.contains('%')).unwrap();
        assert!(mace_line.contains("faster") || mace_line.contains("no clear difference"));
    }

    #[test]
    fn the_window_figure_is_drawn_when_windows_csv_exists() {
        let recs = records();
        let refs: Vec<&TrialRecord> = recs.iter().collect();
        let stats = finish_stats(&["maze".into()], &Strategy::ALL, &refs);
        let dir = temp_dir("winplot");
        let plots: Vec<String> = write_plots(&dir, &stats, &refs)
            .unwrap()
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert!(!plots.iter().any(|p| p.starts_with("windows_")), "no windows.csv: {plots:?}");
        std::fs::write(dir.join(WINDOWS_FILE), windows_report::tests::FIXTURE).unwrap();
        std::fs::write(dir.join(SUMMARY_FILE), "map,strategy,seed\n").unwrap();
        let plots = write_plots(&dir, &stats, &refs).unwrap();
        let png = plots.iter().find(|p| p.ends_with("windows_maze.png")).expect("window figure");
        assert!(image::open(png).unwrap().width() > 600);
        let w = read_window_data(&dir).unwrap().unwrap();
        let input = window_plot_input("maze", &w.summaries("maze", &Strategy::ALL, &refs));
        let labels: Vec<&str> = input.groups.iter().map(|g| g.label.as_str()).collect();
        assert_eq!(labels, ["MACE windows", "Rendezvous meetings"]);
        // 4 MACE trials: both pursued 1 unforced + 1 forced window, both met.
        assert_eq!(input.groups[0].per_trial[2], [0.5, 0.0, 0.0]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
