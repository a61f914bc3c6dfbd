//! The grid of `mace tune`: the configurations of MACE's three window parameters
//! (`windows.interval_steps` = `Δc`, `windows.lookahead_steps` = `δ`, `windows.missed_limit`)
//! that one stage runs, built from axes.
//!
//! `δ` is usually given as a fraction of `Δc` ([`Fraction`], exact to 1/10000) and rounded to
//! whole steps half to even: that is the rounding every `δ` of the hand-run tuning in
//! docs/tuning.md shows (150 × 0.15 = 22.5 → 22, 450 × 0.15 = 67.5 → 68, 259 × 0.15 = 38.85
//! → 39). The arithmetic is on integers, so no value depends on binary floating point.
//!
//! Stage 1 defaults to the documented screen, `Δc` ∈ {1, 2, 3} × `Δc0`, `δ` ∈ {0.15, 0.3} ×
//! `Δc`, `missed_limit` ∈ {2, 4} ([`Axes::stage1_default`]); stage 2 refines around stage 1's
//! choice ([`Axes::stage2`]).

use serde::{Deserialize, Serialize};
use std::fmt;

/// Parts of one in a [`Fraction`].
pub const FRACTION_SCALE: u64 = 10_000;

/// Stage 2 lowers the chosen fraction by this much (0.05) ...
const STAGE2_FRACTION_STEP: u32 = 500;
/// ... but not below this (0.05).
const STAGE2_FRACTION_FLOOR: u32 = 500;
/// Stage 2 tries the chosen `missed_limit` and this many more.
const STAGE2_MISSED_STEP: u32 = 2;

/// A fraction of `Δc` in (0, 1], exact to 1/10000: `Fraction(1500)` is 0.15.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Fraction(pub u32);

impl Fraction {
    /// Parses a decimal in (0, 1] with at most four decimals: `0.15`, `.3`, `1`.
    ///
    /// # Errors
    /// Text for the error message, e.g. ``lookahead fraction `1.5` is not in (0, 1]``.
    pub fn parse(text: &str) -> Result<Fraction, String> {
        let t = text.trim();
        let bad = || {
            format!(
                "lookahead fraction `{text}` is not a decimal in (0, 1] with at most 4 decimals"
            )
        };
        let (whole, decimals) = t.split_once('.').unwrap_or((t, ""));
        if (whole.is_empty() && decimals.is_empty())
            || decimals.len() > 4
            || !whole.chars().all(|c| c.is_ascii_digit())
            || !decimals.chars().all(|c| c.is_ascii_digit())
        {
            return Err(bad());
        }
        let whole: u64 = if whole.is_empty() { 0 } else { whole.parse().map_err(|_| bad())? };
        let mut parts = 0u64;
        for (k, c) in decimals.chars().enumerate() {
            parts += u64::from(c.to_digit(10).unwrap_or(0)) * 10u64.pow(3 - k as u32);
        }
        let value = whole.saturating_mul(FRACTION_SCALE).saturating_add(parts);
        if value == 0 || value > FRACTION_SCALE {
            return Err(format!("lookahead fraction `{text}` is not in (0, 1]"));
        }
        Ok(Fraction(value as u32))
    }

    /// `δ` for `interval` steps: `interval × self`, rounded to whole steps half to even.
    pub fn of(self, interval: u64) -> u64 {
        div_half_even(u128::from(interval) * u128::from(self.0), u128::from(FRACTION_SCALE))
    }

    /// The fraction `lookahead / interval`, to the nearest 1/10000 (half to even); `interval`
    /// must be at least 1.
    pub fn between(lookahead: u64, interval: u64) -> Fraction {
        let v = div_half_even(
            u128::from(lookahead) * u128::from(FRACTION_SCALE),
            u128::from(interval.max(1)),
        );
        Fraction(v.min(u64::from(u32::MAX)) as u32)
    }
}

impl fmt::Display for Fraction {
    /// `0.15`, `0.05`, `1`: no trailing zeros.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let whole = u64::from(self.0) / FRACTION_SCALE;
        let rest = u64::from(self.0) % FRACTION_SCALE;
        if rest == 0 {
            return write!(f, "{whole}");
        }
        let digits = format!("{rest:04}");
        write!(f, "{whole}.{}", digits.trim_end_matches('0'))
    }
}

/// `n / d` rounded to the nearest integer, halves to the even one.
fn div_half_even(n: u128, d: u128) -> u64 {
    let (q, r) = (n / d, n % d);
    let up = match (2 * r).cmp(&d) {
        std::cmp::Ordering::Greater => true,
        std::cmp::Ordering::Equal => q % 2 == 1,
        std::cmp::Ordering::Less => false,
    };
    (q + u128::from(up)).min(u128::from(u64::MAX)) as u64
}

/// One configuration of the window parameters. Ordered as the tables list them: by `Δc`,
/// then `δ`, then `missed_limit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Point {
    /// `windows.interval_steps` (`Δc`).
    pub interval_steps: u64,
    /// `windows.lookahead_steps` (`δ`).
    pub lookahead_steps: u64,
    /// `windows.missed_limit`.
    pub missed_limit: u32,
    /// `δ / Δc` as the grid gave it (or, for an absolute `δ`, to the nearest 1/10000): what
    /// stage 2 refines.
    pub fraction: Fraction,
}

impl fmt::Display for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Δc {} δ {} ml {}", self.interval_steps, self.lookahead_steps, self.missed_limit)
    }
}

/// How a stage gives `δ`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lookahead {
    /// Fractions of each `Δc` (`--lookahead-frac`).
    Fractions(Vec<Fraction>),
    /// Steps, the same for every `Δc` (`--lookahead`).
    Steps(Vec<u64>),
}

/// The axes of one stage: every combination is a configuration.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Axes {
    /// `Δc` values, steps.
    pub intervals: Vec<u64>,
    /// `δ` values.
    pub lookahead: Lookahead,
    /// `missed_limit` values.
    pub missed_limits: Vec<u32>,
}

impl Axes {
    /// The documented stage-1 screen for a map whose untuned `Δc` is `base`: `Δc` ∈ {1, 2, 3}
    /// × `base`, `δ` ∈ {0.15, 0.3} × `Δc`, `missed_limit` ∈ {2, 4}.
    pub fn stage1_default(base: u64) -> Axes {
        Axes {
            intervals: vec![base, 2 * base, 3 * base],
            lookahead: Lookahead::Fractions(vec![Fraction(1500), Fraction(3000)]),
            missed_limits: vec![2, 4],
        }
    }

    /// Stage 2 around stage 1's choice `chosen` (multiple `m` of `base`, fraction `f`, limit
    /// `l`): `Δc` ∈ {`Δc − base`, `Δc`, `Δc + base`} without values below `base` (so {m − 1,
    /// m, m + 1} × `base` with m − 1 ≥ 1), `δ` ∈ {f − 0.05, f} × `Δc` with the lower fraction
    /// at least 0.05, `missed_limit` ∈ {l, l + 2}.
    pub fn stage2(chosen: &Point, base: u64) -> Axes {
        let c = chosen.interval_steps;
        let mut intervals = Vec::new();
        if c >= base.saturating_mul(2) && base > 0 {
            intervals.push(c - base);
        }
        intervals.push(c);
        intervals.push(c.saturating_add(base));
        let f = chosen.fraction.0;
        let lower = f.saturating_sub(STAGE2_FRACTION_STEP).max(STAGE2_FRACTION_FLOOR).min(f);
        let mut fractions = vec![Fraction(lower), Fraction(f)];
        fractions.dedup();
        let l = chosen.missed_limit;
        Axes {
            intervals,
            lookahead: Lookahead::Fractions(fractions),
            missed_limits: vec![l, l.saturating_add(STAGE2_MISSED_STEP)],
        }
    }

    /// Every configuration, in table order, without repeats (two fractions that round to
    /// the same `δ` give one configuration, the first fraction's).
    ///
    /// # Errors
    /// Text for a bad-input message: an empty axis, a `Δc` of 0, or an absolute `δ` above a
    /// `Δc` (`δ` may not exceed `Δc`).
    pub fn points(&self) -> Result<Vec<Point>, String> {
        if self.intervals.is_empty() {
            return Err("--interval: no value".into());
        }
        if self.missed_limits.is_empty() {
            return Err("--missed-limit: no value".into());
        }
        if self.intervals.contains(&0) {
            return Err("--interval: Δc must be at least 1 step, got 0".into());
        }
        let mut points = Vec::new();
        for &interval in &self.intervals {
            let lookaheads: Vec<(u64, Fraction)> = match &self.lookahead {
                Lookahead::Fractions(fs) if fs.is_empty() => {
                    return Err("--lookahead-frac: no value".into());
                }
                Lookahead::Steps(ss) if ss.is_empty() => {
                    return Err("--lookahead: no value".into());
                }
                Lookahead::Fractions(fs) => fs.iter().map(|&f| (f.of(interval), f)).collect(),
                Lookahead::Steps(ss) => {
                    let mut v = Vec::new();
                    for &s in ss {
                        if s > interval {
                            return Err(format!(
                                "--lookahead {s} exceeds --interval {interval}: δ may not be \
                                 longer than Δc (give smaller values, or --lookahead-frac)"
                            ));
                        }
                        v.push((s, Fraction::between(s, interval)));
                    }
                    v
                }
            };
            for &(lookahead_steps, fraction) in &lookaheads {
                for &missed_limit in &self.missed_limits {
                    points.push(Point {
                        interval_steps: interval,
                        lookahead_steps,
                        missed_limit,
                        fraction,
                    });
                }
            }
        }
        let mut seen = std::collections::BTreeSet::new();
        points.retain(|p| seen.insert((p.interval_steps, p.lookahead_steps, p.missed_limit)));
        points.sort_unstable();
        Ok(points)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triples(points: &[Point]) -> Vec<(u64, u64, u32)> {
        points.iter().map(|p| (p.interval_steps, p.lookahead_steps, p.missed_limit)).collect()
    }

    #[test]
    fn fractions_parse_exactly_and_print_back() {
        assert_eq!(Fraction::parse("0.15"), Ok(Fraction(1500)));
        assert_eq!(Fraction::parse(".3"), Ok(Fraction(3000)));
        assert_eq!(Fraction::parse("1"), Ok(Fraction(10_000)));
        assert_eq!(Fraction::parse(" 0.0625 "), Ok(Fraction(625)));
        for bad in ["0", "0.0", "1.5", "-0.1", "abc", "", ".", "0.12345", "1e-2"] {
            assert!(Fraction::parse(bad).is_err(), "{bad}");
        }
        assert_eq!(Fraction(1500).to_string(), "0.15");
        assert_eq!(Fraction(500).to_string(), "0.05");
        assert_eq!(Fraction(10_000).to_string(), "1");
        assert_eq!(Fraction(625).to_string(), "0.0625");
    }

    #[test]
    fn lookahead_rounds_half_to_even_as_the_documented_values() {
        // docs/tuning.md: 150 × 0.15 → 22, 450 × 0.15 → 68, 259 × 0.15 → 39, 777 × 0.15 →
        // 117, 993 × 0.15 → 149, 518 × 0.1 → 52, 1324 × 0.1 → 132.
        let f = |p: u32, dc: u64| Fraction(p).of(dc);
        assert_eq!(f(1500, 150), 22);
        assert_eq!(f(1500, 450), 68);
        assert_eq!(f(1500, 259), 39);
        assert_eq!(f(1500, 777), 117);
        assert_eq!(f(1500, 993), 149);
        assert_eq!(f(1000, 518), 52);
        assert_eq!(f(1000, 1324), 132);
        assert_eq!(f(3000, 777), 233);
        assert_eq!(Fraction::between(68, 450), Fraction(1511));
        assert_eq!(Fraction::between(45, 450), Fraction(1000));
    }

    #[test]
    fn the_default_stage1_is_the_documented_maze_screen() {
        let p = Axes::stage1_default(150).points().unwrap();
        assert_eq!(
            triples(&p),
            [
                (150, 22, 2),
                (150, 22, 4),
                (150, 45, 2),
                (150, 45, 4),
                (300, 45, 2),
                (300, 45, 4),
                (300, 90, 2),
                (300, 90, 4),
                (450, 68, 2),
                (450, 68, 4),
                (450, 135, 2),
                (450, 135, 4),
            ]
        );
    }

    #[test]
    fn stage2_from_the_maze_choice_is_the_documented_maze_stage2() {
        let stage1 = Axes::stage1_default(150).points().unwrap();
        let chosen =
            stage1.iter().find(|p| (p.interval_steps, p.missed_limit) == (450, 2)).unwrap();
        assert_eq!((chosen.lookahead_steps, chosen.fraction), (68, Fraction(1500)));
        let axes = Axes::stage2(chosen, 150);
        assert_eq!(axes.intervals, [300, 450, 600]);
        assert_eq!(axes.lookahead, Lookahead::Fractions(vec![Fraction(1000), Fraction(1500)]));
        assert_eq!(axes.missed_limits, [2, 4]);
        assert_eq!(
            triples(&axes.points().unwrap()),
            [
                (300, 30, 2),
                (300, 30, 4),
                (300, 45, 2),
                (300, 45, 4),
                (450, 45, 2),
                (450, 45, 4),
                (450, 68, 2),
                (450, 68, 4),
                (600, 60, 2),
                (600, 60, 4),
                (600, 90, 2),
                (600, 90, 4),
            ]
        );
    }

    #[test]
    fn stage2_drops_intervals_below_the_base_and_fractions_below_the_floor() {
        let at = |interval_steps, fraction, missed_limit| Point {
            interval_steps,
            lookahead_steps: Fraction(fraction).of(interval_steps),
            missed_limit,
            fraction: Fraction(fraction),
        };
        // m = 1: no 0 × base.
        let a = Axes::stage2(&at(150, 1500, 4), 150);
        assert_eq!(a.intervals, [150, 300]);
        assert_eq!(a.missed_limits, [4, 6]);
        // f = 0.05 is already the floor: one fraction.
        let a = Axes::stage2(&at(300, 500, 2), 150);
        assert_eq!(a.lookahead, Lookahead::Fractions(vec![Fraction(500)]));
        // f = 0.08: the lower one is the floor.
        let a = Axes::stage2(&at(300, 800, 2), 150);
        assert_eq!(a.lookahead, Lookahead::Fractions(vec![Fraction(500), Fraction(800)]));
        // A chosen Δc below the base (a hand-given grid) keeps itself.
        assert_eq!(Axes::stage2(&at(100, 1500, 2), 150).intervals, [100, 250]);
    }

    #[test]
    fn absolute_lookaheads_and_bad_axes() {
        let axes = Axes {
            intervals: vec![450, 300],
            lookahead: Lookahead::Steps(vec![68, 45]),
            missed_limits: vec![2],
        };
        assert_eq!(
            triples(&axes.points().unwrap()),
            [(300, 45, 2), (300, 68, 2), (450, 45, 2), (450, 68, 2)]
        );
        let too_long = Axes { lookahead: Lookahead::Steps(vec![500]), ..axes.clone() };
        assert!(too_long.points().unwrap_err().contains("exceeds --interval 450"));
        let zero = Axes { intervals: vec![0], ..axes.clone() };
        assert!(zero.points().unwrap_err().contains("at least 1"));
        let none = Axes { missed_limits: vec![], ..axes };
        assert!(none.points().is_err());
        // Two fractions that round to one δ give one configuration.
        let same = Axes {
            intervals: vec![10],
            lookahead: Lookahead::Fractions(vec![Fraction(1000), Fraction(1001)]),
            missed_limits: vec![2],
        };
        assert_eq!(same.points().unwrap().len(), 1);
    }
}
