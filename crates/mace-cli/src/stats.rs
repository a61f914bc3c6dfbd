//! Summary statistics of a batch of trials: finish-step statistics per strategy (mean, min,
//! max, std, mean of the worst 25%), the paired comparison of two strategies
//! ([`paired`]: per-seed differences, 95 % intervals, verdicts), the per-step mean ± std
//! coverage band behind the coverage-over-time plots, and plain-text tables for the
//! terminal. Pure arithmetic on plain numbers; it knows nothing of trials, files or
//! plotting.
//!
//! Conventions, chosen once for every number `mace` prints or plots:
//! - **std is the population standard deviation** (divide by `n`, numpy's default `ddof=0`),
//!   so a single trial has std 0 rather than an undefined value. (The paired t interval of
//!   [`paired`] uses the sample standard deviation of the differences, as it must.)
//! - **"worst 25%"** is the mean of the largest `⌈n/4⌉` finish steps: at least one trial,
//!   and for `n` not divisible by 4 it rounds up (n = 5 → 2 trials, n = 20 → 5).
//! - **Changes** are "change in finish time; negative = faster": A − B over B
//!   ([`paired::SIGN_CONVENTION`]).
//! - **Display rounding** is the same in every table and figure: whole steps
//!   ([`fmt_steps`]) and percent with one decimal ([`fmt_pct`]); the CSVs keep full
//!   precision.
//! - Sorting uses `f64::total_cmp`, so results never depend on input order.

pub mod paired;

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

/// The median of `values` (the mean of the two middle values for an even count); `None`
/// when empty.
///
/// # Complexity
/// `O(n log n)` for the sort.
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 { v[n / 2] } else { (v[n / 2 - 1] + v[n / 2]) / 2.0 })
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
/// trial out of the mean (every trial's series starts at step 0 where `progress.csv` has a step-0 row, else at its
/// first sample).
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

    /// Whether the band has no steps.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
}

/// Formats one row per strategy with aligned columns: finished / trials, mean, min, max, std
/// and worst-25% mean of the finish steps, in whole steps. Ends with a newline.
///
/// ```text
/// strategy       finished  mean   min   max  std  worst 25%
/// MACE              20/20  3012  2410  3890  401       3655
/// ```
pub fn format_finish_table(rows: &[(String, FinishStats)]) -> String {
    let header = ["strategy", "finished", "mean", "min", "max", "std", "worst 25%"];
    let mut table = vec![header.map(String::from).to_vec()];
    for (name, s) in rows {
        table.push(vec![
            name.clone(),
            format!("{}/{}", s.n_finished, s.n),
            fmt_steps(s.mean),
            fmt_steps(s.min),
            fmt_steps(s.max),
            fmt_steps(s.std),
            fmt_steps(s.worst25_mean),
        ]);
    }
    align(&table, &[false; 7])
}

/// Formats the paired comparison of each strategy in `rows` against one baseline: pairs
/// used, the change of the mean (percent, steps, 95 % interval in percent), seeds won / lost
/// / tied, the verdict, and the change of the worst-25 % mean with its interval and verdict.
/// Signs follow [`paired::SIGN_CONVENTION`]. Ends with a newline.
///
/// ```text
/// strategy  pairs  mean change  steps  95% interval     won/lost/tied  verdict  worst 25%  95% interval     verdict
/// MACE         20       +10.5%   +413  [+6.3%, +14.6%]  4/15/1         slower      +11.8%  [+2.0%, +20.1%]  slower
/// ```
pub fn format_comparison_table(rows: &[(String, paired::PairedComparison)]) -> String {
    let header = [
        "strategy",
        "pairs",
        "mean change",
        "steps",
        "95% interval",
        "won/lost/tied",
        "verdict",
        "worst 25%",
        "95% interval",
        "verdict",
    ];
    let mut table = vec![header.map(String::from).to_vec()];
    for (name, c) in rows {
        table.push(vec![
            name.clone(),
            c.pairs.to_string(),
            fmt_pct(c.mean.pct),
            fmt_signed_steps(c.mean.steps),
            fmt_pct_interval(c.mean.ci_pct),
            format!("{}/{}/{}", c.wins, c.losses, c.ties),
            c.mean.verdict.as_str().to_string(),
            fmt_pct(c.worst25.pct),
            fmt_pct_interval(c.worst25.ci_pct),
            c.worst25.verdict.as_str().to_string(),
        ]);
    }
    let text = [false, false, false, false, true, true, true, false, true, true];
    align(&table, &text)
}

/// Aligns a table of text cells, two spaces between columns: the first column (a name) and
/// the columns marked in `text` left-aligned, the others (numbers) right-aligned.
fn align(table: &[Vec<String>], text: &[bool]) -> String {
    let columns = table.first().map_or(0, Vec::len);
    let widths: Vec<usize> = (0..columns)
        .map(|c| table.iter().map(|row| row[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in table {
        let mut line = String::new();
        for (c, cell) in row.iter().enumerate() {
            let _ = if c == 0 {
                write!(line, "{cell:<w$}", w = widths[c])
            } else if text.get(c).copied().unwrap_or(false) {
                write!(line, "  {cell:<w$}", w = widths[c])
            } else {
                write!(line, "  {cell:>w$}", w = widths[c])
            };
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Whole steps (`4362`), or `-` for a value that is not finite. Every table and figure
/// label shows steps this way.
pub fn fmt_steps(v: f64) -> String {
    if v.is_finite() { format!("{v:.0}") } else { "-".to_string() }
}

/// Whole steps with a sign (`+413`, `-27`), or `-`.
pub fn fmt_signed_steps(v: f64) -> String {
    if v.is_finite() { format!("{v:+.0}") } else { "-".to_string() }
}

/// Percent with one decimal and a sign (`-10.5%`), or `-`.
pub fn fmt_pct(v: f64) -> String {
    if v.is_finite() { format!("{v:+.1}%") } else { "-".to_string() }
}

/// An interval in percent (`[-15.4%, -5.5%]`), or `-` when it cannot be computed.
pub fn fmt_pct_interval((lo, hi): (f64, f64)) -> String {
    if lo.is_finite() && hi.is_finite() {
        format!("[{}, {}]", fmt_pct(lo), fmt_pct(hi))
    } else {
        "-".to_string()
    }
}

/// A captured share in whole percent (`34%`, `-12%`), or `-` for one not given.
pub fn fmt_share(v: f64) -> String {
    // `+ 0.0` turns a share that rounds to −0 into 0.
    if v.is_finite() { format!("{:.0}%", (100.0 * v).round() + 0.0) } else { "-".to_string() }
}

/// A captured share's interval (`[12%, 55%]`), or `-`.
pub fn fmt_share_interval((lo, hi): (f64, f64)) -> String {
    if lo.is_finite() && hi.is_finite() {
        format!("[{}, {}]", fmt_share(lo), fmt_share(hi))
    } else {
        "-".to_string()
    }
}

/// Formats captured shares (`stats::paired::CapturedShare`): seeds used, the share and its
/// 95 % interval. Ends with a newline.
///
/// ```text
/// strategy  seeds  captured share  95% interval
/// MACE         20             12%  [-8%, 30%]
/// ```
pub fn format_share_table(rows: &[(String, paired::CapturedShare)]) -> String {
    let header = ["strategy", "seeds", "captured share", "95% interval"];
    let mut table = vec![header.map(String::from).to_vec()];
    for (name, c) in rows {
        table.push(vec![
            name.clone(),
            c.triples.to_string(),
            fmt_share(c.share),
            fmt_share_interval(c.ci),
        ]);
    }
    align(&table, &[false, false, false, true])
}

/// An interval in whole steps (`[-610, -214]`), or `-`.
pub fn fmt_steps_interval((lo, hi): (f64, f64)) -> String {
    if lo.is_finite() && hi.is_finite() {
        format!("[{}, {}]", fmt_signed_steps(lo), fmt_signed_steps(hi))
    } else {
        "-".to_string()
    }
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
    fn median_by_hand() {
        assert_eq!(median(&[]), None);
        assert_eq!(median(&[5.0, 1.0, 3.0]), Some(3.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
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
    fn finish_table_aligns_columns_in_whole_steps() {
        let mace = FinishStats::from_steps(&[90.0, 91.0]).unwrap();
        let opp = FinishStats::from_steps(&[100.0, 100.0]).unwrap();
        let rows = vec![("mace".to_string(), mace), ("Opportunistic".to_string(), opp)];
        let table = format_finish_table(&rows);
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 3, "{table}");
        assert!(lines[0].starts_with("strategy ") && lines[0].ends_with("worst 25%"), "{table}");
        // Right-aligned numeric columns end at the same character position on every line;
        // the mean 90.5 shows as a whole step, like every other table and figure label.
        let mean_end = lines[0].find("mean").unwrap() + "mean".len();
        assert_eq!(&lines[1][mean_end - 2..mean_end], "90", "{table}");
        assert_eq!(&lines[2][mean_end - 3..mean_end], "100", "{table}");
        assert!(!table.contains('.'), "whole steps only: {table}");
    }

    #[test]
    fn comparison_table_shows_change_interval_and_verdict() {
        let seeded = |v: &[f64]| -> Vec<(u64, f64)> {
            v.iter().enumerate().map(|(i, &x)| (i as u64, x)).collect()
        };
        let a = seeded(&[100.0, 110.0, 90.0, 120.0]);
        let b = seeded(&[110.0, 115.0, 100.0, 125.0]);
        let c = paired::compare(&a, &b).unwrap();
        let table = format_comparison_table(&[("MACE".to_string(), c)]);
        let lines: Vec<&str> = table.lines().collect();
        assert!(lines[0].starts_with("strategy  pairs  mean change"), "{table}");
        // The hand-computed example of `paired`: -6.7 %, [-10.7 %, -2.6 %], faster.
        for want in ["-6.7%", "-8", "[-10.7%, -2.6%]", "4/0/0", "faster"] {
            assert!(lines[1].contains(want), "{want} missing: {table}");
        }
        assert_eq!(fmt_pct_interval((f64::NAN, 1.0)), "-");
        assert_eq!(fmt_steps_interval((-610.4, -213.6)), "[-610, -214]");
        assert_eq!(fmt_signed_steps(412.6), "+413");
    }
}
