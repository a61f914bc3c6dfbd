//! Summary statistics of a batch of trials: finish-step statistics per strategy (mean, min,
//! max, std, mean of the worst 25%), percentage change against a baseline strategy, the
//! per-step mean ± std coverage band behind the coverage-over-time plots, and a plain-text
//! table for the terminal. Pure arithmetic on plain numbers; it knows nothing of trials,
//! files or plotting.
//!
//! Conventions, chosen once for every number `mace` prints or plots:
//! - **std is the population standard deviation** (divide by `n`, numpy's default `ddof=0`),
//!   so a single trial has std 0 rather than an undefined value.
//! - **"worst 25%"** is the mean of the largest `⌈n/4⌉` finish steps: at least one trial,
//!   and for `n` not divisible by 4 it rounds up (n = 5 → 2 trials, n = 20 → 5).
//! - Sorting uses `f64::total_cmp`, so results never depend on input order.

use std::fmt::Write as _;

/// Finish-step statistics of one strategy on one map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinishStats {
    /// Number of trials.
    pub n: usize,
    /// How many of them reached the coverage target (the others count with their last step,
    /// i.e. `max_steps`, which understates how long they would have taken).
    pub n_finished: usize,
    /// Mean finish step.
    pub mean: f64,
    /// Smallest finish step.
    pub min: f64,
    /// Largest finish step.
    pub max: f64,
    /// Population standard deviation of the finish steps.
    pub std: f64,
    /// Size of the worst group, `⌈n/4⌉`.
    pub worst25_n: usize,
    /// Mean of the `⌈n/4⌉` largest finish steps.
    pub worst25_mean: f64,
    /// Smallest finish step inside the worst group (the lower whisker of the worst-25% panel;
    /// its upper whisker is [`FinishStats::max`]).
    pub worst25_min: f64,
}

impl FinishStats {
    /// Statistics of `steps`, every trial counted as finished. `None` for an empty slice.
    /// Only tests build statistics without finished flags; runs use [`Self::from_trials`].
    ///
    /// # Complexity
    /// `O(n log n)` for the sort.
    #[cfg(test)]
    pub fn from_steps(steps: &[f64]) -> Option<FinishStats> {
        let mut stats = Self::compute(steps)?;
        stats.n_finished = steps.len();
        Some(stats)
    }

    /// Statistics of `(steps, finished)` pairs. Unfinished trials take part with their step
    /// count (the caller passes `max_steps` for them), as the paper's plots do; `n_finished`
    /// says how many there were. `None` for an empty slice.
    ///
    /// # Complexity
    /// `O(n log n)` for the sort.
    pub fn from_trials(trials: &[(f64, bool)]) -> Option<FinishStats> {
        let steps: Vec<f64> = trials.iter().map(|&(s, _)| s).collect();
        let mut stats = Self::compute(&steps)?;
        stats.n_finished = trials.iter().filter(|&&(_, done)| done).count();
        Some(stats)
    }

    fn compute(steps: &[f64]) -> Option<FinishStats> {
        if steps.is_empty() {
            return None;
        }
        let mut sorted = steps.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let (mean, std) = mean_std(&sorted);
        let worst25_n = worst25_count(n);
        let worst = &sorted[n - worst25_n..];
        Some(FinishStats {
            n,
            n_finished: 0,
            mean,
            min: sorted[0],
            max: sorted[n - 1],
            std,
            worst25_n,
            worst25_mean: mean_std(worst).0,
            worst25_min: worst[0],
        })
    }
}

/// The size of the worst-25% group of `n` trials: `⌈n/4⌉` (0 only for `n = 0`).
pub fn worst25_count(n: usize) -> usize {
    n.div_ceil(4)
}

/// Change of `value` against `baseline` in percent: `100 · (value − baseline) / baseline`.
/// Negative means fewer steps than the baseline, i.e. faster. A zero baseline gives an
/// infinite or NaN result, which [`format_finish_table`] prints as `-`.
pub fn change_pct(value: f64, baseline: f64) -> f64 {
    100.0 * (value - baseline) / baseline
}

/// Mean and population std of `values` (two passes, so the variance is never negative).
/// `(NaN, NaN)` for an empty slice.
fn mean_std(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// Per-step mean and std of global and shared coverage over a set of trials of one strategy.
///
/// A trial that has ended keeps its final value for every later step: a team that has
/// finished exploring still knows what it knew, and averaging only the trials still running
/// would make the curves drop when a fast trial ends. This is what the paper's curves show
/// (they rise to the target and stay there). Steps before a trial's first sample leave that
/// trial out of the mean (in practice every trial starts at step 1, so this does not arise).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoverageBand {
    /// The steps, increasing: every step that occurs in any trial's series.
    pub steps: Vec<u64>,
    /// Number of trials that contributed to each step.
    pub n: Vec<usize>,
    /// Mean global coverage (fraction 0–1) at each step.
    pub global_mean: Vec<f64>,
    /// Population std of global coverage at each step.
    pub global_std: Vec<f64>,
    /// Mean shared coverage at each step.
    pub shared_mean: Vec<f64>,
    /// Population std of shared coverage at each step.
    pub shared_std: Vec<f64>,
}

impl CoverageBand {
    /// Aggregates per-trial series of `(step, global, shared)`. Each series may have its own
    /// length; samples need not be sorted (they are sorted by step, and of two samples with
    /// the same step the later one in the series counts).
    ///
    /// # Complexity
    /// `O(T · S)` for `T` trials and `S` distinct steps, plus the sorts.
    pub fn from_trials<S: AsRef<[(u64, f64, f64)]>>(trials: &[S]) -> CoverageBand {
        let series: Vec<Vec<(u64, f64, f64)>> = trials
            .iter()
            .map(|t| {
                let mut s = t.as_ref().to_vec();
                // Stable, so the later of two same-step samples stays last.
                s.sort_by_key(|&(step, _, _)| step);
                s
            })
            .collect();
        let mut steps: Vec<u64> = series.iter().flatten().map(|&(step, _, _)| step).collect();
        steps.sort_unstable();
        steps.dedup();

        let mut band = CoverageBand {
            steps: Vec::with_capacity(steps.len()),
            n: Vec::with_capacity(steps.len()),
            global_mean: Vec::with_capacity(steps.len()),
            global_std: Vec::with_capacity(steps.len()),
            shared_mean: Vec::with_capacity(steps.len()),
            shared_std: Vec::with_capacity(steps.len()),
        };
        // `cursor[t]` is the number of samples of trial `t` at or before the current step.
        let mut cursor = vec![0usize; series.len()];
        let mut global = Vec::with_capacity(series.len());
        let mut shared = Vec::with_capacity(series.len());
        for &step in &steps {
            global.clear();
            shared.clear();
            for (t, s) in series.iter().enumerate() {
                while cursor[t] < s.len() && s[cursor[t]].0 <= step {
                    cursor[t] += 1;
                }
                if let Some(&(_, g, sh)) = cursor[t].checked_sub(1).map(|i| &s[i]) {
                    global.push(g);
                    shared.push(sh);
                }
            }
            let (gm, gs) = mean_std(&global);
            let (sm, ss) = mean_std(&shared);
            band.steps.push(step);
            band.n.push(global.len());
            band.global_mean.push(gm);
            band.global_std.push(gs);
            band.shared_mean.push(sm);
            band.shared_std.push(ss);
        }
        band
    }

    /// Number of steps in the band.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether the band has no steps.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
}

/// Formats one row per strategy with aligned columns: finished / trials, mean, min, max, std
/// and worst-25% mean of the finish steps, and — when `baseline` names one of the rows
/// (case-insensitively) — the change of the mean and of the worst-25% mean against that row
/// in percent (negative = faster). Ends with a newline.
///
/// ```text
/// strategy       finished    mean     min     max    std  worst 25%  mean vs opportunistic  worst 25% vs opportunistic
/// mace              20/20  3012.4  2410.0  3890.0  401.2     3655.0                  -3.1%                       -9.8%
/// ```
pub fn format_finish_table(rows: &[(String, FinishStats)], baseline: Option<&str>) -> String {
    let base = baseline.and_then(|b| rows.iter().find(|(name, _)| name.eq_ignore_ascii_case(b)));
    let mut header = vec![
        "strategy".to_string(),
        "finished".to_string(),
        "mean".to_string(),
        "min".to_string(),
        "max".to_string(),
        "std".to_string(),
        "worst 25%".to_string(),
    ];
    if let Some((name, _)) = base {
        header.push(format!("mean vs {name}"));
        header.push(format!("worst 25% vs {name}"));
    }
    let mut table = vec![header];
    for (name, s) in rows {
        let mut row = vec![
            name.clone(),
            format!("{}/{}", s.n_finished, s.n),
            steps_cell(s.mean),
            steps_cell(s.min),
            steps_cell(s.max),
            steps_cell(s.std),
            steps_cell(s.worst25_mean),
        ];
        if let Some((_, b)) = base {
            row.push(pct_cell(change_pct(s.mean, b.mean)));
            row.push(pct_cell(change_pct(s.worst25_mean, b.worst25_mean)));
        }
        table.push(row);
    }

    let columns = table[0].len();
    let widths: Vec<usize> = (0..columns)
        .map(|c| table.iter().map(|row| row[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in &table {
        let mut line = String::new();
        for (c, cell) in row.iter().enumerate() {
            // The strategy name is text and reads best left-aligned; numbers align right.
            let _ = if c == 0 {
                write!(line, "{cell:<w$}", w = widths[c])
            } else {
                write!(line, "  {cell:>w$}", w = widths[c])
            };
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

fn steps_cell(v: f64) -> String {
    if v.is_finite() { format!("{v:.1}") } else { "-".to_string() }
}

fn pct_cell(v: f64) -> String {
    if v.is_finite() { format!("{v:+.1}%") } else { "-".to_string() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn finish_stats_by_hand() {
        // Sorted: 1 2 3 4 10. Mean 4; deviations -3 -2 -1 0 6 → squares 9 4 1 0 36 = 50;
        // population variance 10. ⌈5/4⌉ = 2 worst: 4 and 10 → mean 7, lower whisker 4.
        let s = FinishStats::from_steps(&[10.0, 2.0, 4.0, 1.0, 3.0]).unwrap();
        assert_eq!((s.n, s.n_finished, s.worst25_n), (5, 5, 2));
        assert!(close(s.mean, 4.0));
        assert!(close(s.min, 1.0) && close(s.max, 10.0));
        assert!(close(s.std, 10f64.sqrt()));
        assert!(close(s.worst25_mean, 7.0));
        assert!(close(s.worst25_min, 4.0));
    }

    #[test]
    fn worst25_rounds_up() {
        assert_eq!(
            (0..=9).map(worst25_count).collect::<Vec<_>>(),
            vec![0, 1, 1, 1, 1, 2, 2, 2, 2, 3]
        );
        assert_eq!(worst25_count(20), 5);
        // One trial: it is its own worst quarter, and its std is 0 (population).
        let s = FinishStats::from_steps(&[7.0]).unwrap();
        assert!(close(s.worst25_mean, 7.0) && close(s.std, 0.0));
        // Eight trials: the worst two.
        let s = FinishStats::from_steps(&[1., 2., 3., 4., 5., 6., 7., 8.]).unwrap();
        assert!(close(s.worst25_mean, 7.5));
    }

    #[test]
    fn order_does_not_matter_and_empty_is_none() {
        let a = FinishStats::from_steps(&[5.0, 1.0, 9.0, 3.0]).unwrap();
        let b = FinishStats::from_steps(&[9.0, 3.0, 1.0, 5.0]).unwrap();
        assert_eq!(a, b);
        assert!(FinishStats::from_steps(&[]).is_none());
        assert!(FinishStats::from_trials(&[]).is_none());
    }

    #[test]
    fn unfinished_trials_count_with_their_steps() {
        let s = FinishStats::from_trials(&[(100.0, true), (500.0, false), (200.0, true)]).unwrap();
        assert_eq!((s.n, s.n_finished), (3, 2));
        assert!(close(s.max, 500.0));
        assert!(close(s.mean, 800.0 / 3.0));
    }

    #[test]
    fn change_pct_by_hand() {
        assert!(close(change_pct(90.0, 100.0), -10.0));
        assert!(close(change_pct(123.0, 100.0), 23.0));
        assert!(!change_pct(1.0, 0.0).is_finite());
    }

    #[test]
    fn coverage_band_holds_final_values_after_a_trial_ends() {
        // Trial A ends at step 2 with (0.6, 0.4); trial B runs to step 3.
        let a = vec![(1, 0.2, 0.1), (2, 0.6, 0.4)];
        let b = vec![(1, 0.4, 0.3), (2, 0.8, 0.6), (3, 1.0, 1.0)];
        let band = CoverageBand::from_trials(&[a, b]);
        assert_eq!(band.steps, vec![1, 2, 3]);
        assert_eq!(band.n, vec![2, 2, 2]);
        let want_gm = [0.3, 0.7, 0.8];
        let want_gs = [0.1, 0.1, 0.2];
        let want_sm = [0.2, 0.5, 0.7];
        let want_ss = [0.1, 0.1, 0.3];
        for i in 0..3 {
            assert!(close(band.global_mean[i], want_gm[i]), "step {i}: {band:?}");
            assert!(close(band.global_std[i], want_gs[i]), "step {i}: {band:?}");
            assert!(close(band.shared_mean[i], want_sm[i]), "step {i}: {band:?}");
            assert!(close(band.shared_std[i], want_ss[i]), "step {i}: {band:?}");
        }
    }

    #[test]
    fn coverage_band_sorts_samples_and_skips_trials_not_yet_started() {
        // Trial B only starts at step 3, and its samples come unsorted; at step 3 the later of
        // the two same-step samples (0.5) counts.
        let a: Vec<(u64, f64, f64)> = vec![(1, 0.1, 0.1), (4, 0.2, 0.2)];
        let b: Vec<(u64, f64, f64)> = vec![(4, 0.9, 0.9), (3, 0.7, 0.7), (3, 0.5, 0.5)];
        let band = CoverageBand::from_trials(&[a.as_slice(), b.as_slice()]);
        assert_eq!(band.steps, vec![1, 3, 4]);
        assert_eq!(band.n, vec![1, 2, 2]);
        assert!(close(band.global_mean[0], 0.1) && close(band.global_std[0], 0.0));
        assert!(close(band.global_mean[1], 0.3));
        assert!(close(band.shared_mean[2], 0.55));
        assert!(CoverageBand::from_trials::<Vec<_>>(&[]).is_empty());
    }

    #[test]
    fn table_aligns_columns_and_compares_with_the_baseline() {
        let mace = FinishStats::from_steps(&[90.0, 90.0]).unwrap();
        let opp = FinishStats::from_steps(&[100.0, 100.0]).unwrap();
        let rows = vec![("mace".to_string(), mace), ("Opportunistic".to_string(), opp)];
        let table = format_finish_table(&rows, Some("opportunistic"));
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 3, "{table}");
        assert!(lines[0].starts_with("strategy "), "{table}");
        assert!(lines[0].ends_with("worst 25% vs Opportunistic"), "{table}");
        assert!(lines[1].starts_with("mace ") && lines[1].ends_with("-10.0%"), "{table}");
        assert!(lines[2].ends_with("+0.0%"), "{table}");
        // Right-aligned numeric columns end at the same character position on every line.
        let mean_end = lines[0].find("mean").unwrap() + "mean".len();
        assert_eq!(&lines[1][mean_end - 4..mean_end], "90.0", "{table}");
        assert_eq!(&lines[2][mean_end - 5..mean_end], "100.0", "{table}");

        let plain = format_finish_table(&rows, None);
        assert!(!plain.contains(" vs "), "{plain}");
        assert!(plain.lines().next().unwrap().ends_with("worst 25%"), "{plain}");
    }
}
