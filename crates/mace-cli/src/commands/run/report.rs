//! The end-of-run outputs computed from the finished trials: `aggregate.csv` (finish-step
//! statistics per map and strategy, and each strategy's change against Opportunistic), the
//! same table on the terminal, and per map the finish-step and coverage figures. Shared by
//! `mace run` and `mace merge`, so both give the same files for the same trials.

use super::csv_out::{TrialRecord, write_atomically};
use crate::plots::{self, COVERAGE_STEM, CoveragePlotInput, FINISH_STEM, FinishPlotInput};
use crate::stats::{self, CoverageBand, FinishStats};
use mace_sim::Strategy;
use std::io::Write;
use std::path::{Path, PathBuf};

/// File name of the aggregate table.
pub const AGGREGATE_FILE: &str = "aggregate.csv";
/// Folder of the figures inside a run directory.
pub const PLOTS_DIR: &str = "plots";

/// Columns of `aggregate.csv`, in order.
pub const AGGREGATE_HEADER: [&str; 13] = [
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
    "mean_change_vs_opportunistic_pct",
    "worst25_change_vs_opportunistic_pct",
];

/// The label of a strategy in tables and figures.
pub fn label(s: Strategy) -> &'static str {
    s.label()
}

/// Finish statistics of one map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapStats {
    /// Map name.
    pub map: String,
    /// Per strategy present among the trials, in run order.
    pub strategies: Vec<(Strategy, FinishStats)>,
}

impl MapStats {
    fn baseline(&self) -> Option<&FinishStats> {
        self.strategies.iter().find(|(s, _)| *s == Strategy::Opportunistic).map(|(_, f)| f)
    }
}

/// Statistics of `records` per map (in `maps` order) and strategy (in `strategies` order);
/// a map or strategy without trials is left out.
pub fn finish_stats(
    maps: &[String],
    strategies: &[Strategy],
    records: &[&TrialRecord],
) -> Vec<MapStats> {
    maps.iter()
        .filter_map(|map| {
            let per: Vec<(Strategy, FinishStats)> = strategies
                .iter()
                .filter_map(|&s| {
                    let trials: Vec<(f64, bool)> = records
                        .iter()
                        .filter(|r| r.row.key.map == *map && r.row.key.strategy == s)
                        .map(|r| (r.row.steps as f64, r.row.finished))
                        .collect();
                    FinishStats::from_trials(&trials).map(|f| (s, f))
                })
                .collect();
            (!per.is_empty()).then(|| MapStats { map: map.clone(), strategies: per })
        })
        .collect()
}

/// Writes `dir/aggregate.csv` (through a temporary file). The change columns are empty
/// when Opportunistic is not among the map's trials.
///
/// # Errors
/// When the file cannot be written; the error names it.
pub fn write_aggregate(dir: &Path, stats: &[MapStats]) -> anyhow::Result<()> {
    write_atomically(&dir.join(AGGREGATE_FILE), |w| {
        w.write_record(AGGREGATE_HEADER)?;
        for m in stats {
            let base = m.baseline();
            for (s, f) in &m.strategies {
                let change = |v: f64, b: Option<f64>| {
                    b.map(|b| stats::change_pct(v, b))
                        .filter(|c| c.is_finite())
                        .map_or_else(String::new, |c| c.to_string())
                };
                w.write_record([
                    m.map.clone(),
                    s.name().to_string(),
                    f.n.to_string(),
                    f.n_finished.to_string(),
                    f.mean.to_string(),
                    f.min.to_string(),
                    f.max.to_string(),
                    f.std.to_string(),
                    f.worst25_n.to_string(),
                    f.worst25_mean.to_string(),
                    f.worst25_min.to_string(),
                    change(f.mean, base.map(|b| b.mean)),
                    change(f.worst25_mean, base.map(|b| b.worst25_mean)),
                ])?;
            }
        }
        Ok(())
    })
}

/// Prints one finish table per map (`stats::format_finish_table`).
///
/// # Errors
/// When `out` cannot be written.
pub fn print_tables(out: &mut dyn Write, stats: &[MapStats]) -> anyhow::Result<()> {
    for m in stats {
        let rows: Vec<(String, FinishStats)> =
            m.strategies.iter().map(|(s, f)| (label(*s).to_string(), *f)).collect();
        let baseline = m.baseline().map(|_| label(Strategy::Opportunistic));
        let sign = if baseline.is_some() {
            "; \"vs\": change in finish steps, negative = faster"
        } else {
            ""
        };
        writeln!(
            out,
            "{} (finish step, {} trials{sign}):",
            m.map,
            rows.iter().map(|(_, f)| f.n).sum::<usize>()
        )?;
        write!(out, "{}", stats::format_finish_table(&rows, baseline))?;
    }
    Ok(())
}

/// Writes `plots/finish_steps_<map>` and `plots/coverage_<map>` (PNG and SVG) for each map;
/// returns the paths written.
///
/// # Errors
/// When a figure cannot be drawn or written.
pub fn write_plots(
    dir: &Path,
    stats: &[MapStats],
    records: &[&TrialRecord],
) -> anyhow::Result<Vec<PathBuf>> {
    let plots_dir = dir.join(PLOTS_DIR);
    let mut written = Vec::new();
    for m in stats {
        let finish = FinishPlotInput {
            map: m.map.clone(),
            strategies: m.strategies.iter().map(|(s, f)| (label(*s).to_string(), *f)).collect(),
        };
        written.extend(plots::write_finish_plot(
            &plots_dir,
            &format!("{FINISH_STEM}_{}", m.map),
            &finish,
        )?);
        let series = m
            .strategies
            .iter()
            .map(|(s, _)| {
                let trials: Vec<Vec<(u64, f64, f64)>> = records
                    .iter()
                    .filter(|r| r.row.key.map == m.map && r.row.key.strategy == *s)
                    .map(|r| {
                        r.progress
                            .iter()
                            .map(|p| (p.step, f64::from(p.global), f64::from(p.shared)))
                            .collect()
                    })
                    .collect();
                (label(*s).to_string(), CoverageBand::from_trials(&trials))
            })
            // A strategy whose trials have no samples (zero-step trials) has no curve.
            .filter(|(_, band)| !band.is_empty())
            .collect();
        let coverage = CoveragePlotInput { map: m.map.clone(), series };
        written.extend(plots::write_coverage_plot(
            &plots_dir,
            &format!("{COVERAGE_STEM}_{}", m.map),
            &coverage,
        )?);
    }
    Ok(written)
}
