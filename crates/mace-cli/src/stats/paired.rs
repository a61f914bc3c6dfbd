//! Paired comparison of two strategies on one map: each seed starts both from the same cell,
//! so the per-seed difference of their finish steps removes the start's luck from the
//! comparison. Pure arithmetic on `(seed, finish step)` lists; it knows nothing of trials,
//! files or tables.
//!
//! Conventions (the same in every table, CSV and document `mace` writes):
//! - **Sign: change in finish time, A − B over B; negative = A is faster.** A is the strategy
//!   being judged, B the baseline.
//! - **Pairing:** only seeds present for both strategies take part (a shard or an
//!   interrupted run can lack some); [`PairedComparison::pairs`] says how many, and
//!   [`PairedComparison::only_a`] / [`PairedComparison::only_b`] how many were left out.
//! - **Mean: the paired t interval.** The statistic is a mean of independent per-seed
//!   differences, for which the t interval is the textbook exact-under-normality interval
//!   and, by the central limit theorem, close to nominal at 20 pairs and more even when the
//!   differences are skewed; it is cheap, has no simulation noise, and can be checked by
//!   hand (see the tests).
//! - **Worst 25 %: a paired bootstrap, expanded percentile interval.** The mean of the
//!   worst `⌈n/4⌉` finish steps is a tail statistic (an average of order statistics); no t
//!   interval applies to a difference of two of them. Seed indices are resampled with
//!   replacement (the same indices for both strategies, which keeps the pairing), each
//!   strategy's worst-25 % mean is recomputed on the resample, and quantiles of the
//!   [`BOOTSTRAP_RESAMPLES`] differences (linear interpolation between order statistics,
//!   numpy's default) are the interval. The plain percentile interval (the 2.5 % and
//!   97.5 % quantiles) is too narrow for small samples — a bootstrap distribution has the
//!   spread of the data divided by `n`, not `n − 1`, and normal rather than t tails — so
//!   the quantiles are taken at `Φ(−√(n/(n−1)) · t_{n−1, 0.975})` and its complement
//!   instead (Hesterberg's expanded percentile interval; at 20 pairs that is the 1.6 % and
//!   98.4 % quantiles, at 100 pairs 2.3 % and 97.7 %). A simulation test
//!   (`interval_coverage_by_simulation`) measured 95 % intervals covering the true change
//!   92 % of the time at 20 pairs and 94 % at 100, against 89 % / 94 % for the plain
//!   percentile interval and 82 % / 91 % for BCa, whose jackknife acceleration is unstable
//!   for a tail statistic. The resampling is driven by ChaCha8 seeded with
//!   [`BOOTSTRAP_SEED`] for every comparison, so the interval is the same on every run and
//!   machine.
//! - **Percent:** a change in percent is the change in steps divided by B's value of the
//!   same statistic on the paired seeds; the interval in percent is the interval in steps
//!   divided by the same number (B's value is taken as the fixed scale, its own uncertainty
//!   is not propagated), so steps and percent always agree in sign and verdict.
//! - **Verdict at 95 %:** `faster` when the whole interval is below 0, `slower` when it is
//!   above 0, otherwise (it contains 0, or cannot be computed: fewer than two pairs for the
//!   mean, fewer than [`MIN_BOOTSTRAP_PAIRS`] for the worst 25 %) `no clear difference`.

use super::worst25_count;
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use statrs::distribution::{ContinuousCDF as _, Normal, StudentsT};
use std::collections::BTreeMap;

/// The sign convention, written above every table of changes (terminal, `results.md`) and
/// in the column docs of `aggregate.csv` and `comparisons.csv`.
pub const SIGN_CONVENTION: &str = "change in finish time; negative = faster";

/// Confidence level of every interval.
pub const CONFIDENCE: f64 = 0.95;
/// Number of bootstrap resamples for the worst-25 % interval.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;
/// The fewest pairs for which [`compare`] gives a worst-25 % interval (and so a verdict
/// other than "no clear difference"). The bootstrap of a tail statistic needs a few
/// seeds: with 2 pairs its interval is just the range of four resamples, and in the
/// coverage simulation 95 % intervals covered the truth 87 % of the time at 4 pairs and
/// 92 % at 8.
pub const MIN_BOOTSTRAP_PAIRS: usize = 8;
/// Seed of the bootstrap's ChaCha8 generator ("mace" in ASCII), the same for every
/// comparison so results do not depend on the order in which comparisons are made.
pub const BOOTSTRAP_SEED: u64 = 0x6d61_6365;

/// What a 95 % interval says about a change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The whole interval is below 0: A finishes sooner.
    Faster,
    /// The whole interval is above 0: A finishes later.
    Slower,
    /// The interval contains 0 (or there are too few pairs for one).
    NoClearDifference,
}

impl Verdict {
    /// The verdict of the interval `[low, high]`; an interval that is not finite (fewer
    /// than two pairs) gives [`Verdict::NoClearDifference`].
    pub fn of_interval(low: f64, high: f64) -> Verdict {
        if !(low.is_finite() && high.is_finite()) {
            Verdict::NoClearDifference
        } else if high < 0.0 {
            Verdict::Faster
        } else if low > 0.0 {
            Verdict::Slower
        } else {
            Verdict::NoClearDifference
        }
    }

    /// The words used in every table and CSV: `faster`, `slower`, `no clear difference`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Faster => "faster",
            Verdict::Slower => "slower",
            Verdict::NoClearDifference => "no clear difference",
        }
    }
}

/// The change of one statistic (mean, or worst-25 % mean) from B to A on the paired seeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// A's value of the statistic, steps.
    pub a: f64,
    /// B's value of the statistic, steps.
    pub b: f64,
    /// `a − b`, steps (for the mean: the mean of the per-seed differences).
    pub steps: f64,
    /// `100 · (a − b) / b`.
    pub pct: f64,
    /// The 95 % interval of `steps` (NaN ends with fewer than two pairs).
    pub ci_steps: (f64, f64),
    /// `ci_steps` in percent of `b`.
    pub ci_pct: (f64, f64),
    /// What the interval says.
    pub verdict: Verdict,
}

impl Change {
    fn new(a: f64, b: f64, ci_steps: (f64, f64)) -> Change {
        let pct = |v: f64| 100.0 * v / b;
        Change {
            a,
            b,
            steps: a - b,
            pct: pct(a - b),
            ci_steps,
            ci_pct: (pct(ci_steps.0), pct(ci_steps.1)),
            verdict: Verdict::of_interval(ci_steps.0, ci_steps.1),
        }
    }
}

/// A paired comparison of strategy A against baseline B on one map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairedComparison {
    /// Seeds present for both (the pairs used).
    pub pairs: usize,
    /// Seeds only A has (left out).
    pub only_a: usize,
    /// Seeds only B has (left out).
    pub only_b: usize,
    /// Seeds on which A finished in fewer steps than B.
    pub wins: usize,
    /// Seeds on which A took more steps than B.
    pub losses: usize,
    /// Seeds on which both took the same number of steps.
    pub ties: usize,
    /// Change of the mean finish step (paired t interval).
    pub mean: Change,
    /// Change of the mean of the worst `⌈pairs/4⌉` finish steps (paired bootstrap, expanded
    /// percentile interval). Each strategy's worst group is its own: the seeds need not be
    /// the same, so there are no wins or losses for this statistic.
    pub worst25: Change,
}

/// The seeds both lists share, in increasing seed order, with A's and B's finish steps; and
/// how many seeds each list has that the other lacks. A seed listed twice keeps its last
/// value.
pub fn pair_by_seed(a: &[(u64, f64)], b: &[(u64, f64)]) -> (Vec<(f64, f64)>, usize, usize) {
    let a: BTreeMap<u64, f64> = a.iter().copied().collect();
    let b: BTreeMap<u64, f64> = b.iter().copied().collect();
    let pairs: Vec<(f64, f64)> =
        a.iter().filter_map(|(seed, &x)| b.get(seed).map(|&y| (x, y))).collect();
    let n = pairs.len();
    (pairs, a.len() - n, b.len() - n)
}

/// Compares A's finish steps with B's, paired by seed. `None` when no seed is shared.
///
/// # Complexity
/// `O(n log n)` for the pairing plus `O(R · n)` for the bootstrap, `R` =
/// [`BOOTSTRAP_RESAMPLES`].
pub fn compare(a: &[(u64, f64)], b: &[(u64, f64)]) -> Option<PairedComparison> {
    let (pairs, only_a, only_b) = pair_by_seed(a, b);
    if pairs.is_empty() {
        return None;
    }
    let (xa, xb): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
    let diffs: Vec<f64> = pairs.iter().map(|&(x, y)| x - y).collect();
    let n = pairs.len() as f64;
    let mean_a = xa.iter().sum::<f64>() / n;
    let mean_b = xb.iter().sum::<f64>() / n;
    let worst_a = worst25_mean(&mut xa.clone());
    let worst_b = worst25_mean(&mut xb.clone());
    Some(PairedComparison {
        pairs: pairs.len(),
        only_a,
        only_b,
        wins: diffs.iter().filter(|&&d| d < 0.0).count(),
        losses: diffs.iter().filter(|&&d| d > 0.0).count(),
        ties: diffs.iter().filter(|&&d| d == 0.0).count(),
        mean: Change::new(mean_a, mean_b, paired_t_interval(&diffs, CONFIDENCE)),
        worst25: Change::new(
            worst_a,
            worst_b,
            if pairs.len() >= MIN_BOOTSTRAP_PAIRS {
                bootstrap_worst25_interval(
                    &xa,
                    &xb,
                    BOOTSTRAP_RESAMPLES,
                    BOOTSTRAP_SEED,
                    CONFIDENCE,
                )
            } else {
                (f64::NAN, f64::NAN)
            },
        ),
    })
}

/// A strategy's **captured share** of the gain that perfect communication gives over
/// Opportunistic on one map: `(T_opp − T_S) / (T_opp − T_perfect)` with `T` the mean finish
/// step over the seeds all three share. 1 (100 %) is as fast as perfect communication, 0 is
/// Opportunistic, negative is slower than Opportunistic, above 1 faster than perfect
/// communication.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapturedShare {
    /// Seeds present for the strategy, Opportunistic and perfect communication.
    pub triples: usize,
    /// `T_opp − T_perfect` on those seeds, steps: the gain there is to capture.
    pub gain_steps: f64,
    /// What the paired t interval of the gain says (`Faster`: perfect communication is
    /// faster than Opportunistic, the only case in which a share is given).
    pub gain_verdict: Verdict,
    /// The share (NaN unless `gain_verdict` is `Faster`).
    pub share: f64,
    /// Its 95 % interval: a paired bootstrap over seeds (the same resampled seeds for all
    /// three), expanded percentile. NaN ends when the share is not given, with fewer than
    /// [`MIN_BOOTSTRAP_PAIRS`] seeds, or when the interval is unbounded (more resamples than
    /// a tail holds have no gain).
    pub ci: (f64, f64),
}

/// The captured share of strategy `s` (see [`CapturedShare`]), from the `(seed, finish
/// step)` lists of `s`, Opportunistic and perfect communication. `None` with fewer than two
/// seeds shared by all three.
///
/// # Complexity
/// `O(n log n)` for the matching plus `O(R · n)` for the bootstrap, `R` =
/// [`BOOTSTRAP_RESAMPLES`].
pub fn captured_share(
    s: &[(u64, f64)],
    opportunistic: &[(u64, f64)],
    perfect: &[(u64, f64)],
) -> Option<CapturedShare> {
    let o: BTreeMap<u64, f64> = opportunistic.iter().copied().collect();
    let p: BTreeMap<u64, f64> = perfect.iter().copied().collect();
    let s: BTreeMap<u64, f64> = s.iter().copied().collect();
    // Per seed: (saved by S, saved by perfect communication), both against Opportunistic.
    let saved: Vec<(f64, f64)> = s
        .iter()
        .filter_map(|(seed, &ts)| Some((o.get(seed)? - ts, o.get(seed)? - p.get(seed)?)))
        .collect();
    let n = saved.len();
    if n < 2 {
        return None;
    }
    let mean = |v: &[(f64, f64)]| {
        let k = v.len() as f64;
        (v.iter().map(|x| x.0).sum::<f64>() / k, v.iter().map(|x| x.1).sum::<f64>() / k)
    };
    let (num, gain) = mean(&saved);
    // The gain is perfect communication's saving: "faster" when its interval is above 0.
    let gain_diffs: Vec<f64> = saved.iter().map(|x| -x.1).collect();
    let (lo, hi) = paired_t_interval(&gain_diffs, CONFIDENCE);
    let gain_verdict = Verdict::of_interval(lo, hi);
    let given = gain_verdict == Verdict::Faster;
    let ci = if given && n >= MIN_BOOTSTRAP_PAIRS {
        share_interval(&saved, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, CONFIDENCE)
    } else {
        (f64::NAN, f64::NAN)
    };
    Some(CapturedShare {
        triples: n,
        gain_steps: gain,
        gain_verdict,
        share: if given { num / gain } else { f64::NAN },
        ci,
    })
}

/// The expanded percentile interval of `mean(saved.0) / mean(saved.1)` over `resamples`
/// paired resamples of the seeds. A resample with no gain (`mean(saved.1) ≤ 0`) has no
/// finite share: such resamples count half in each tail, and when they number at least a
/// tail's share of all resamples the interval is unbounded and NaN is returned.
fn share_interval(
    saved: &[(f64, f64)],
    resamples: usize,
    seed: u64,
    confidence: f64,
) -> (f64, f64) {
    let n = saved.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut shares = Vec::with_capacity(resamples);
    let mut no_gain = 0usize;
    for _ in 0..resamples {
        let (mut num, mut den) = (0.0, 0.0);
        for _ in 0..n {
            let (a, b) = saved[rng.random_range(0..n)];
            num += a;
            den += b;
        }
        if den > 0.0 {
            shares.push(num / den);
        } else {
            no_gain += 1;
        }
    }
    let tail = expanded_tail(n, confidence);
    if no_gain as f64 >= tail * resamples as f64 {
        return (f64::NAN, f64::NAN);
    }
    shares.sort_by(f64::total_cmp);
    // The quantiles are positions among all resamples, the ones without a gain sorted
    // half below and half above the finite shares.
    let skip = no_gain as f64 / 2.0;
    let total = resamples as f64;
    let at = |p: f64| {
        let k = ((total - 1.0) * p - skip).clamp(0.0, (shares.len() - 1) as f64);
        quantile_sorted(&shares, k / (shares.len() - 1).max(1) as f64)
    };
    (at(tail), at(1.0 - tail))
}

/// The paired t interval of the mean of `diffs` at `confidence`: `d̄ ± t_{n−1} · s / √n`
/// with `s` the sample standard deviation (divide by `n − 1`). NaN ends for fewer than two
/// values.
pub fn paired_t_interval(diffs: &[f64], confidence: f64) -> (f64, f64) {
    let n = diffs.len();
    if n < 2 {
        return (f64::NAN, f64::NAN);
    }
    let nf = n as f64;
    let mean = diffs.iter().sum::<f64>() / nf;
    let var = diffs.iter().map(|d| (d - mean) * (d - mean)).sum::<f64>() / (nf - 1.0);
    let Ok(t) = StudentsT::new(0.0, 1.0, nf - 1.0) else { return (f64::NAN, f64::NAN) };
    let half = t.inverse_cdf(0.5 + confidence / 2.0) * (var / nf).sqrt();
    (mean - half, mean + half)
}

/// The paired bootstrap interval of `worst25(a) − worst25(b)` at `confidence`: `resamples`
/// draws of `n` seed indices with replacement from ChaCha8 seeded with `seed`, the same
/// indices for `a` and `b`, and the expanded percentile interval of the differences
/// ([`expanded_tail`]). NaN ends for fewer than two pairs (every resample would be the data
/// itself) or when `a` and `b` differ in length.
///
/// # Complexity
/// `O(resamples · n)` (a selection, not a sort, per resample) plus the final sort of the
/// `resamples` differences.
pub fn bootstrap_worst25_interval(
    a: &[f64],
    b: &[f64],
    resamples: usize,
    seed: u64,
    confidence: f64,
) -> (f64, f64) {
    let n = a.len();
    if n < 2 || b.len() != n || resamples == 0 {
        return (f64::NAN, f64::NAN);
    }
    let diffs = bootstrap_worst25_differences(a, b, resamples, seed);
    let tail = expanded_tail(n, confidence);
    (quantile_sorted(&diffs, tail), quantile_sorted(&diffs, 1.0 - tail))
}

/// The sorted bootstrap differences `worst25(a*) − worst25(b*)` of `resamples` paired
/// resamples drawn from ChaCha8 seeded with `seed`.
fn bootstrap_worst25_differences(a: &[f64], b: &[f64], resamples: usize, seed: u64) -> Vec<f64> {
    let n = a.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut ra = vec![0.0; n];
    let mut rb = vec![0.0; n];
    let mut diffs = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        for k in 0..n {
            let i = rng.random_range(0..n);
            ra[k] = a[i];
            rb[k] = b[i];
        }
        diffs.push(worst25_mean(&mut ra) - worst25_mean(&mut rb));
    }
    diffs.sort_by(f64::total_cmp);
    diffs
}

/// The lower quantile of the expanded percentile interval of `n` pairs at `confidence`:
/// `Φ(−√(n/(n−1)) · t_{n−1}((1 + confidence)/2))` (the upper one is its complement). It
/// widens the plain percentile interval by the factor by which a bootstrap distribution is
/// too narrow for small `n`; it tends to `(1 − confidence)/2` as `n` grows.
fn expanded_tail(n: usize, confidence: f64) -> f64 {
    let plain = (1.0 - confidence) / 2.0;
    let (Ok(t), Ok(normal)) = (StudentsT::new(0.0, 1.0, n as f64 - 1.0), Normal::new(0.0, 1.0))
    else {
        return plain;
    };
    let z = (n as f64 / (n as f64 - 1.0)).sqrt() * t.inverse_cdf(0.5 + confidence / 2.0);
    normal.cdf(-z)
}

/// The mean of the `⌈n/4⌉` largest values of `values` (reordered in place). NaN when empty.
fn worst25_mean(values: &mut [f64]) -> f64 {
    let n = values.len();
    if n == 0 {
        return f64::NAN;
    }
    let k = worst25_count(n);
    // After the selection the `k` largest values are the last `k`, in some order.
    values.select_nth_unstable_by(n - k, f64::total_cmp);
    values[n - k..].iter().sum::<f64>() / k as f64
}

/// The `p` quantile of sorted `values` by linear interpolation between the order
/// statistics at `(len − 1) · p` (numpy's default, Hyndman–Fan type 7).
fn quantile_sorted(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let h = (values.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    values[lo] + (values[hi] - values[lo]) * (h - lo as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() < tol
    }

    fn seeded(values: &[f64]) -> Vec<(u64, f64)> {
        values.iter().enumerate().map(|(i, &v)| (i as u64, v)).collect()
    }

    #[test]
    fn paired_t_interval_by_hand() {
        // A = 100 110 90 120, B = 110 115 100 125 on seeds 0..3.
        // Differences A − B: −10 −5 −10 −5; mean −7.5.
        // Deviations ±2.5 → squares 4 × 6.25 = 25; sample variance 25 / 3 = 8.3333;
        // s = 2.886751; standard error s / √4 = 1.443376.
        // t quantile, 3 degrees of freedom, 97.5 %: 3.182446 → half-width 4.593460.
        // Interval −7.5 ± 4.593460 = [−12.093460, −2.906540]: below 0, so "faster".
        // B's mean is 112.5: −7.5 / 112.5 = −6.6667 %, interval [−10.7497 %, −2.5836 %].
        let a = seeded(&[100.0, 110.0, 90.0, 120.0]);
        let b = seeded(&[110.0, 115.0, 100.0, 125.0]);
        let c = compare(&a, &b).unwrap();
        assert_eq!((c.pairs, c.only_a, c.only_b), (4, 0, 0));
        assert_eq!((c.wins, c.losses, c.ties), (4, 0, 0));
        let m = c.mean;
        assert!(close(m.a, 105.0, 1e-12) && close(m.b, 112.5, 1e-12));
        assert!(close(m.steps, -7.5, 1e-12));
        assert!(close(m.ci_steps.0, -12.093460, 1e-5), "{m:?}");
        assert!(close(m.ci_steps.1, -2.906540, 1e-5), "{m:?}");
        assert!(close(m.pct, -6.666667, 1e-5));
        assert!(close(m.ci_pct.0, -10.749742, 1e-5), "{m:?}");
        assert!(close(m.ci_pct.1, -2.583591, 1e-5), "{m:?}");
        assert_eq!(m.verdict, Verdict::Faster);
    }

    #[test]
    fn an_interval_across_zero_is_no_clear_difference() {
        // Differences +10 −10 +10 −10 (two losses, two wins): mean 0; deviations ±10,
        // sample variance 400 / 3, s = 11.547; half-width 3.182446 · 11.547 / 2 = 18.374,
        // so the interval is [−18.374, 18.374].
        let a = seeded(&[110.0, 90.0, 110.0, 90.0]);
        let b = seeded(&[100.0, 100.0, 100.0, 100.0]);
        let c = compare(&a, &b).unwrap();
        assert_eq!((c.wins, c.losses, c.ties), (2, 2, 0));
        assert!(close(c.mean.ci_steps.1, 18.374, 1e-3), "{:?}", c.mean);
        assert_eq!(c.mean.verdict, Verdict::NoClearDifference);
        // A slower by a constant on 8 seeds: zero spread, both intervals are the point,
        // above 0.
        let slower = seeded(&[105.0; 8]);
        let base = seeded(&[100.0; 8]);
        let c = compare(&slower, &base).unwrap();
        assert_eq!(c.mean.ci_steps, (5.0, 5.0));
        assert_eq!((c.mean.verdict, c.worst25.verdict), (Verdict::Slower, Verdict::Slower));
        // A strategy against itself: every seed a tie, no difference.
        let c = compare(&base, &base).unwrap();
        assert_eq!((c.ties, c.mean.verdict), (8, Verdict::NoClearDifference));
    }

    #[test]
    fn verdicts_from_interval_ends() {
        assert_eq!(Verdict::of_interval(-3.0, -1.0), Verdict::Faster);
        assert_eq!(Verdict::of_interval(1.0, 3.0), Verdict::Slower);
        assert_eq!(Verdict::of_interval(-1.0, 1.0), Verdict::NoClearDifference);
        assert_eq!(Verdict::of_interval(-1.0, 0.0), Verdict::NoClearDifference, "0 inside");
        assert_eq!(Verdict::of_interval(f64::NAN, f64::NAN), Verdict::NoClearDifference);
        assert_eq!(Verdict::NoClearDifference.as_str(), "no clear difference");
    }

    #[test]
    fn only_shared_seeds_are_paired() {
        // Seed 3 only for A, seeds 7 and 8 only for B; seeds 1 and 2 pair up.
        let a = [(1, 10.0), (2, 20.0), (3, 30.0)];
        let b = [(8, 1.0), (2, 25.0), (1, 12.0), (7, 1.0)];
        let (pairs, only_a, only_b) = pair_by_seed(&a, &b);
        assert_eq!(pairs, vec![(10.0, 12.0), (20.0, 25.0)]);
        assert_eq!((only_a, only_b), (1, 2));
        let c = compare(&a, &b).unwrap();
        assert_eq!((c.pairs, c.only_a, c.only_b, c.wins), (2, 1, 2, 2));
        assert!(close(c.mean.a, 15.0, 1e-12), "A's mean on the paired seeds only");
        assert!(compare(&a, &[(9, 1.0)]).is_none());
        // One pair: a difference but no interval, hence no verdict.
        let c = compare(&[(0, 5.0)], &[(0, 9.0)]).unwrap();
        assert!(c.mean.ci_steps.0.is_nan() && c.worst25.ci_steps.0.is_nan());
        assert_eq!(c.mean.verdict, Verdict::NoClearDifference);
    }

    #[test]
    fn bootstrap_of_two_pairs_by_hand() {
        // A = 10 20, B = 15 12; the worst ⌈2/4⌉ = 1 trial is the maximum. The four equally
        // likely ordered resamples of the two seeds give max(A*) − max(B*):
        //   (0,0): 10 − 15 = −5;  (0,1), (1,0): 20 − 15 = +5;  (1,1): 20 − 12 = +8.
        // So the bootstrap distribution is −5 (1/4), +5 (1/2), +8 (1/4). With 2 pairs the
        // expanded tail is Φ(−√2 · 12.706) ≈ 0, so the interval runs from the smallest to
        // the largest difference, −5 and +8 (each end holds about 2 500 of 10 000 draws).
        // The point estimate is 20 − 15 = +5; the interval spans 0.
        let ci =
            bootstrap_worst25_interval(&[10.0, 20.0], &[15.0, 12.0], 10_000, BOOTSTRAP_SEED, 0.95);
        assert_eq!(ci, (-5.0, 8.0));
        // `compare` gives the point estimate but no interval for so few pairs.
        let c = compare(&seeded(&[10.0, 20.0]), &seeded(&[15.0, 12.0])).unwrap();
        assert_eq!(c.worst25.steps, 5.0);
        assert!(close(c.worst25.pct, 100.0 * 5.0 / 15.0, 1e-12));
        assert!(c.worst25.ci_steps.0.is_nan());
        assert_eq!(c.worst25.verdict, Verdict::NoClearDifference);
    }

    #[test]
    fn bootstrap_is_deterministic_and_exact_for_a_shift() {
        let a: Vec<f64> = (0..40).map(|i| 1000.0 + ((i * 37) % 23) as f64 * 10.0).collect();
        // B is A plus 50 on every seed: every resample's worst group is the same seeds for
        // both, so every bootstrap difference is exactly −50.
        let b: Vec<f64> = a.iter().map(|v| v + 50.0).collect();
        let ci = bootstrap_worst25_interval(&a, &b, 2000, BOOTSTRAP_SEED, 0.95);
        assert_eq!(ci, (-50.0, -50.0));
        // Many distinct values, so different draws give different quantiles.
        let noisy: Vec<f64> = (0..40u64).map(|i| 1000.0 + ((i * i * 7919) % 1009) as f64).collect();
        let once = bootstrap_worst25_interval(&noisy, &b, 2000, BOOTSTRAP_SEED, 0.95);
        let twice = bootstrap_worst25_interval(&noisy, &b, 2000, BOOTSTRAP_SEED, 0.95);
        assert_eq!(once, twice);
        assert!(once.0 < once.1);
        let other_seed = bootstrap_worst25_interval(&noisy, &b, 2000, 1, 0.95);
        assert_ne!(once, other_seed, "the generator really drives the resampling");
    }

    #[test]
    fn captured_share_by_hand() {
        // Opportunistic 100 200 300, S 90 180 290, perfect 50 150 250 on seeds 0..2: S saves
        // 10 20 10 (mean 40/3), perfect communication saves 50 every time, so the share is
        // (40/3) / 50 = 0.26667. Too few seeds for an interval.
        let c = captured_share(
            &seeded(&[90.0, 180.0, 290.0]),
            &seeded(&[100.0, 200.0, 300.0]),
            &seeded(&[50.0, 150.0, 250.0]),
        )
        .unwrap();
        assert_eq!(c.triples, 3);
        assert_eq!(c.gain_steps, 50.0);
        assert_eq!(c.gain_verdict, Verdict::Faster);
        assert!(close(c.share, 40.0 / 3.0 / 50.0, 1e-12), "{}", c.share);
        assert!(c.ci.0.is_nan());
        // Only the seeds all three share count: seed 2 of S has no perfect-comm trial.
        let c = captured_share(
            &seeded(&[90.0, 180.0, 290.0]),
            &seeded(&[100.0, 200.0, 300.0]),
            &seeded(&[50.0, 150.0]),
        )
        .unwrap();
        assert_eq!(c.triples, 2);
        assert!(close(c.share, 15.0 / 50.0, 1e-12));
        // No clear gain: no share.
        let c = captured_share(
            &seeded(&[90.0, 180.0, 290.0]),
            &seeded(&[100.0, 200.0, 300.0]),
            &seeded(&[90.0, 210.0, 300.0]),
        )
        .unwrap();
        assert_eq!(c.gain_verdict, Verdict::NoClearDifference);
        assert!(c.share.is_nan());
        assert!(captured_share(&seeded(&[1.0]), &seeded(&[2.0]), &seeded(&[1.0])).is_none());
    }

    #[test]
    fn a_constant_share_has_a_zero_width_interval() {
        // S saves half of what perfect communication saves on every seed, so every resample
        // has the share 0.5 exactly.
        let opp: Vec<f64> = (0..20).map(|i| 1000.0 + 37.0 * f64::from(i % 7)).collect();
        let gain: Vec<f64> = (0..20).map(|i| 100.0 + 10.0 * f64::from(i % 5)).collect();
        let perfect: Vec<f64> = opp.iter().zip(&gain).map(|(o, g)| o - g).collect();
        let s: Vec<f64> = opp.iter().zip(&gain).map(|(o, g)| o - g / 2.0).collect();
        let c = captured_share(&seeded(&s), &seeded(&opp), &seeded(&perfect)).unwrap();
        assert!(close(c.share, 0.5, 1e-12));
        assert!(close(c.ci.0, 0.5, 1e-12) && close(c.ci.1, 0.5, 1e-12), "{:?}", c.ci);
        // A noisy share has an interval around it, the same on every call.
        let noisy: Vec<f64> = s
            .iter()
            .enumerate()
            .map(|(i, v)| v + 40.0 * f64::from((i as u32 * 7) % 5) - 80.0)
            .collect();
        let a = captured_share(&seeded(&noisy), &seeded(&opp), &seeded(&perfect)).unwrap();
        let b = captured_share(&seeded(&noisy), &seeded(&opp), &seeded(&perfect)).unwrap();
        assert_eq!(a, b);
        assert!(a.ci.0 < a.share && a.share < a.ci.1, "{a:?}");
    }

    #[test]
    fn expanded_tails_by_hand() {
        // n = 20: t(19, 0.975) = 2.093024, × √(20/19) = 1.025978 → 2.147397; Φ(−2.147397)
        // = 0.015881. n = 100: t(99) = 1.984217 × √(100/99) = 1.994213 → Φ = 0.023064.
        assert!(close(expanded_tail(20, 0.95), 0.015881, 2e-6), "{}", expanded_tail(20, 0.95));
        assert!(close(expanded_tail(100, 0.95), 0.023064, 2e-6), "{}", expanded_tail(100, 0.95));
        assert!(expanded_tail(100_000, 0.95) > 0.02499);
    }

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile_sorted(&v, 0.0), 1.0);
        assert_eq!(quantile_sorted(&v, 1.0), 5.0);
        // numpy.quantile([1,2,3,4,5], 0.1) = 1.4
        assert!(close(quantile_sorted(&v, 0.1), 1.4, 1e-12));
        let mut w = [4.0, 1.0, 3.0, 2.0, 9.0];
        // ⌈5/4⌉ = 2 worst: 4 and 9.
        assert_eq!(worst25_mean(&mut w), 6.5);
    }

    /// The plain percentile interval of sorted bootstrap differences.
    fn plain_percentile(d: &[f64]) -> (f64, f64) {
        (quantile_sorted(d, 0.025), quantile_sorted(d, 0.975))
    }

    fn bca(d: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
        let norm = Normal::new(0.0, 1.0).unwrap();
        let est = worst25_mean(&mut a.to_vec()) - worst25_mean(&mut b.to_vec());
        let below = d.iter().filter(|&&x| x < est).count() as f64
            + 0.5 * d.iter().filter(|&&x| x == est).count() as f64;
        let z0 = norm.inverse_cdf((below / d.len() as f64).clamp(1e-6, 1.0 - 1e-6));
        let n = a.len();
        let jack: Vec<f64> = (0..n)
            .map(|i| {
                let mut ja: Vec<f64> =
                    a.iter().enumerate().filter(|(k, _)| *k != i).map(|(_, v)| *v).collect();
                let mut jb: Vec<f64> =
                    b.iter().enumerate().filter(|(k, _)| *k != i).map(|(_, v)| *v).collect();
                worst25_mean(&mut ja) - worst25_mean(&mut jb)
            })
            .collect();
        let jm = jack.iter().sum::<f64>() / n as f64;
        let num: f64 = jack.iter().map(|x| (jm - x).powi(3)).sum();
        let den: f64 = jack.iter().map(|x| (jm - x).powi(2)).sum::<f64>().powf(1.5);
        let acc = if den > 0.0 { num / (6.0 * den) } else { 0.0 };
        let adj = |z: f64| norm.cdf(z0 + (z0 + z) / (1.0 - acc * (z0 + z)));
        let za = norm.inverse_cdf(0.025);
        (quantile_sorted(d, adj(za)), quantile_sorted(d, adj(-za)))
    }

    /// How often the intervals cover the true change, by simulation: per seed a shared start
    /// effect (normal, sd 600 steps) plus each strategy's own skewed noise (exponential,
    /// mean 300 steps), B shifted by `delta` against A. The two marginals differ by the shift
    /// only, so the true change of the mean and of the worst-25 % mean are both `−delta`.
    /// Slow in debug builds, hence ignored; `cargo test --release -p mace-cli --
    /// --ignored interval_coverage --nocapture` prints the rates quoted in
    /// `docs/statistics.md`.
    #[test]
    #[ignore]
    fn interval_coverage_by_simulation() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut normal = || {
            // Box–Muller.
            let (u, v): (f64, f64) =
                (rng.random_range(f64::EPSILON..1.0), rng.random_range(0.0..1.0));
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        };
        let mut noise = ChaCha8Rng::seed_from_u64(8);
        let mut expo = move || -300.0 * noise.random_range(f64::EPSILON..1.0f64).ln();
        let delta = 200.0;
        for n in [4usize, 8, 12, 20, 100] {
            let reps = 400;
            let (mut mean_hits, mut worst_hits) = (0, 0);
            let (mut plain_hits, mut bca_hits) = (0, 0);
            for _ in 0..reps {
                let mut a = Vec::with_capacity(n);
                let mut b = Vec::with_capacity(n);
                for seed in 0..n as u64 {
                    let start = 600.0 * normal();
                    a.push((seed, 4000.0 + start + expo()));
                    b.push((seed, 4000.0 + start + expo() + delta));
                }
                let (xa, xb): (Vec<f64>, Vec<f64>) =
                    a.iter().zip(&b).map(|(x, y)| (x.1, y.1)).unzip();
                let diffs: Vec<f64> = xa.iter().zip(&xb).map(|(x, y)| x - y).collect();
                let (lo, hi) = paired_t_interval(&diffs, CONFIDENCE);
                mean_hits += usize::from(lo <= -delta && -delta <= hi);
                let (lo, hi) =
                    bootstrap_worst25_interval(&xa, &xb, 2000, BOOTSTRAP_SEED, CONFIDENCE);
                worst_hits += usize::from(lo <= -delta && -delta <= hi);
                let d = bootstrap_worst25_differences(&xa, &xb, 2000, BOOTSTRAP_SEED);
                let (lo, hi) = plain_percentile(&d);
                plain_hits += usize::from(lo <= -delta && -delta <= hi);
                let (lo, hi) = bca(&d, &xa, &xb);
                bca_hits += usize::from(lo <= -delta && -delta <= hi);
            }
            let rate = |hits: usize| hits as f64 / reps as f64;
            let (m, w) = (rate(mean_hits), rate(worst_hits));
            println!(
                "n = {n}: paired t {m:.3}; worst 25 %: expanded percentile {w:.3}, plain \
                 percentile {:.3}, BCa {:.3}",
                rate(plain_hits),
                rate(bca_hits)
            );
            if n < 20 {
                continue;
            }
            assert!((0.90..=0.99).contains(&m), "t interval coverage {m}");
            assert!((0.90..=0.99).contains(&w), "bootstrap coverage {w}");
        }
    }
}
