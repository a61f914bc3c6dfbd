//! The text of `docs/results.md`, made from one experiment run: the finish-step table, the
//! paired comparisons (main seeds, and the paper's first 20 seeds as a secondary table),
//! coverage, connectivity, the window tables, the side-by-side with the paper and where
//! the time goes. Every comparative sentence is chosen by a paired verdict
//! ([`crate::stats::paired::Verdict`]): "faster" or "slower" only when the 95 % interval
//! excludes zero, "no clear difference" otherwise. Numbers are formatted by the same
//! functions as the terminal table ([`crate::stats::fmt_pct`] and friends), so the two
//! agree to the digit.

use super::{Connectivity, FIGURES_DIR, PAPER_SEEDS, TUNING_SEEDS};
use crate::commands::run::csv_out::TrialRecord;
use crate::commands::run::manifest::Manifest;
use crate::commands::run::report::{self, MapStats, WindowData, comparison_caption, label};
use crate::plots::{self, COVERAGE_STEM, FINISH_STEM, WINDOWS_STEM};
use crate::stats::paired::{BOOTSTRAP_RESAMPLES, Change, PairedComparison, Verdict};
use crate::stats::{
    CoverageBand, fmt_pct, fmt_pct_interval, fmt_share, fmt_share_interval, fmt_signed_steps,
    fmt_steps, fmt_steps_interval,
};
use crate::windows_report::{Group, Pursuit, TABLE_NOTE, markdown_table};
use mace_sim::Strategy;
use std::fmt::Write as _;

/// The paper's mean change in finish time of MACE against Opportunistic per map, percent,
/// negative = faster (SPEC §10 reports improvements of 3.1, 1.9, 10.3 and 8.9 %).
pub const PAPER_CHANGE_VS_OPPORTUNISTIC_PCT: [(&str, f64); 4] =
    [("maze", -3.1), ("tunnels", -1.9), ("tunnels_modified", -10.3), ("urban", -8.9)];

/// Everything the report is made from.
#[derive(Debug, Clone, Copy)]
pub(super) struct ReportInputs<'a> {
    /// The run's manifest.
    pub manifest: &'a Manifest,
    /// Statistics over every seed of the run.
    pub stats: &'a [MapStats],
    /// Statistics over the paper's 20 seeds, when the run has more.
    pub stats20: Option<&'a [MapStats]>,
    /// Every trial, in canonical order.
    pub records: &'a [&'a TrialRecord],
    /// The connectivity analysis of each map.
    pub conn: &'a [Connectivity],
    /// The window records, when the run has them.
    pub windows: Option<&'a WindowData>,
    /// The `--ablation` run, when there is one.
    pub ablation: Option<&'a Ablation>,
}

/// The `--ablation` run of the MACE variants, read together with the main run.
#[derive(Debug, Clone)]
pub(super) struct Ablation {
    /// The paper's three, then the [`super::ABLATION`] strategies.
    pub strategies: Vec<Strategy>,
    /// Statistics over both runs' trials (every pair of `strategies` compared).
    pub stats: Vec<MapStats>,
    /// Both runs' trials.
    pub records: Vec<TrialRecord>,
    /// The ablation run's window records.
    pub windows: Option<WindowData>,
}

/// The pairs the report compares: every strategy against each of the paper's baselines
/// (Opportunistic, then Rendezvous), except Opportunistic against Rendezvous (its reverse is
/// listed). `comparisons.csv` in the run directory has every pair.
fn report_pairs(strategies: &[Strategy]) -> Vec<(Strategy, Strategy)> {
    let mut out = Vec::new();
    for b in [Strategy::Opportunistic, Strategy::Rendezvous] {
        if !strategies.contains(&b) {
            continue;
        }
        for &a in strategies {
            if a != b && !(a == Strategy::Opportunistic && b == Strategy::Rendezvous) {
                out.push((a, b));
            }
        }
    }
    out
}

/// How a verdict reads between two strategy names.
fn relation(v: Verdict) -> &'static str {
    match v {
        Verdict::Faster => "is faster than",
        Verdict::Slower => "is slower than",
        Verdict::NoClearDifference => "shows no clear difference from",
    }
}

/// `+10.5 % (95 % interval [+6.3%, +14.6%])`.
fn change_text(c: &Change) -> String {
    format!("{}, 95 % interval {}", fmt_pct(c.pct), fmt_pct_interval(c.ci_pct))
}

/// The paired-comparison table of `stats` for `pairs`, with the paper's figure in a last
/// column when `paper` (MACE against Opportunistic only).
fn comparison_table(
    md: &mut String,
    stats: &[MapStats],
    pairs: &[(Strategy, Strategy)],
    paper: bool,
) {
    let _ = writeln!(
        md,
        "| map | strategy | against | pairs | mean change | steps [95 % interval] | 95 % interval | won / lost / tied | verdict | worst 25 % | 95 % interval | verdict |{}",
        if paper { " paper, mean |" } else { "" }
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|{}",
        if paper { "---|" } else { "" }
    );
    for m in stats {
        for &(a, b) in pairs {
            let Some(c) = m.comparison(a, b) else { continue };
            let paper_cell = if !paper {
                String::new()
            } else if a == Strategy::Mace && b == Strategy::Opportunistic {
                format!(" {} |", paper_change(&m.map).map_or("—".to_string(), fmt_pct))
            } else {
                " |".to_string()
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {}{} | {} | {} {} | {} | {}/{}/{} | {} | {} | {} | {} |{paper_cell}",
                m.map,
                label(a),
                label(b),
                c.pairs,
                if c.only_a + c.only_b > 0 { " (some seeds unpaired)" } else { "" },
                fmt_pct(c.mean.pct),
                fmt_signed_steps(c.mean.steps),
                fmt_steps_interval(c.mean.ci_steps),
                fmt_pct_interval(c.mean.ci_pct),
                c.wins,
                c.losses,
                c.ties,
                c.mean.verdict.as_str(),
                fmt_pct(c.worst25.pct),
                fmt_pct_interval(c.worst25.ci_pct),
                c.worst25.verdict.as_str(),
            );
        }
    }
}

fn paper_change(map: &str) -> Option<f64> {
    PAPER_CHANGE_VS_OPPORTUNISTIC_PCT.iter().find(|(n, _)| *n == map).map(|(_, v)| *v)
}

/// The maps, joined, whose comparison of `a` against `b` has verdict `v` on the statistic
/// `pick` picks; `none` when there is none.
fn maps_with(
    stats: &[MapStats],
    (a, b): (Strategy, Strategy),
    v: Verdict,
    pick: impl Fn(&PairedComparison) -> &Change,
) -> String {
    let names: Vec<&str> = stats
        .iter()
        .filter(|m| m.comparison(a, b).is_some_and(|c| pick(c).verdict == v))
        .map(|m| m.map.as_str())
        .collect();
    if names.is_empty() { "none".to_string() } else { names.join(", ") }
}

/// Per map and strategy: means over trials of the effort counters.
#[derive(Debug, Clone, Copy, Default)]
struct Effort {
    trials: f64,
    robot_steps: f64,
    travel: f64,
    wait: f64,
    redundant: f64,
    link_ups: f64,
    attended: f64,
    scheduled: f64,
    successful: f64,
    forced: f64,
    meetings: f64,
}

fn effort(records: &[&TrialRecord], map: &str, s: Strategy) -> Effort {
    let mut e = Effort::default();
    for r in records.iter().filter(|r| r.row.key.map == map && r.row.key.strategy == s) {
        let c = &r.row.comm;
        e.trials += 1.0;
        e.robot_steps += (r.row.steps as f64) * r.row.distance_m.len() as f64;
        e.travel += c.comm_travel_steps as f64;
        e.wait += c.wait_steps as f64;
        e.redundant += c.redundant_cells as f64;
        e.link_ups += f64::from(c.link_ups);
        e.attended += f64::from(c.windows_attended);
        e.scheduled += f64::from(c.windows_scheduled);
        e.successful += f64::from(c.windows_successful);
        e.forced += f64::from(c.forced_rendezvous);
        e.meetings += f64::from(c.meetings);
    }
    let n = e.trials.max(1.0);
    Effort {
        trials: e.trials,
        robot_steps: e.robot_steps / n,
        travel: e.travel / n,
        wait: e.wait / n,
        redundant: e.redundant / n,
        link_ups: e.link_ups / n,
        attended: e.attended / n,
        scheduled: e.scheduled / n,
        successful: e.successful / n,
        forced: e.forced / n,
        meetings: e.meetings / n,
    }
}

/// Fraction of the common steps (up to the shortest curve) at which `who`'s mean of `pick`
/// is above every other strategy's among the paper's three (the reference conditions are
/// bounds, not rivals).
fn lead_fraction(
    bands: &[(Strategy, CoverageBand)],
    who: Strategy,
    pick: impl Fn(&CoverageBand, usize) -> f64,
) -> f64 {
    let Some((_, mine)) = bands.iter().find(|(s, _)| *s == who) else { return 0.0 };
    let bands: Vec<&(Strategy, CoverageBand)> =
        bands.iter().filter(|(s, _)| Strategy::ALL.contains(s)).collect();
    let others: Vec<&CoverageBand> =
        bands.iter().filter(|(s, _)| *s != who).map(|(_, b)| b).collect();
    let n = bands.iter().map(|(_, b)| b.steps.len()).min().unwrap_or(0);
    if n == 0 {
        return 0.0;
    }
    let lead = (0..n).filter(|&k| others.iter().all(|o| pick(mine, k) > pick(o, k))).count();
    lead as f64 / n as f64
}

/// First step at which the mean shared coverage reaches `level`.
fn first_step_at(band: &CoverageBand, level: f64) -> Option<u64> {
    band.steps.iter().zip(&band.shared_mean).find(|(_, v)| **v >= level).map(|(s, _)| *s)
}

/// `docs/results.md`.
pub(super) fn results_markdown(inp: &ReportInputs<'_>) -> String {
    let manifest = inp.manifest;
    let strategies = &manifest.strategies;
    // The reference conditions have their own section; the paired tables compare strategies.
    let compared: Vec<Strategy> =
        strategies.iter().copied().filter(|s| !Strategy::BOUNDS.contains(s)).collect();
    let pairs = report_pairs(&compared);
    let mut md = String::new();
    let last_seed = manifest.seed_base + manifest.seeds - 1;
    let seeds = format!("{}–{last_seed}", manifest.seed_base);
    let _ = writeln!(md, "# Results: the paper's experiment\n");
    let _ = writeln!(
        md,
        "Generated by `mace experiment` from its own run — edit the generator \
         (`crates/mace-cli/src/commands/experiment/`), not this file. Regenerate everything, \
         trials included, with\n\n```sh\ncargo run --release -- experiment{} --out runs/experiment --docs docs\n```\n",
        if inp.ablation.is_some() { " --ablation" } else { "" }
    );
    let first = manifest.maps.first().map(|m| &m.config);
    let _ = writeln!(
        md,
        "**Protocol** (paper Sec. V-A{}): the four shipped maps, {} robots, {} m LiDAR, \
         line-of-sight communication ({}), seeds {seeds} ({} per map and strategy, each seed the same start \
         for every strategy), stop at {:.0} % shared coverage; the paper's three strategies and two \
         reference conditions, perfect and no communication (see *What communication is worth*). \
         Parameters per map are \
         [`configs/<map>.yaml`](../configs/), shared by all strategies; they were tuned on seeds {}–{} only, \
         disjoint from the reported seeds (see *Tuning* below). Every one of the {} trials {}.\n",
        if manifest.seeds == PAPER_SEEDS {
            String::new()
        } else {
            format!(", with {} seeds instead of the paper's {PAPER_SEEDS}", manifest.seeds)
        },
        first.map_or(0, |c| c.team_size),
        first.map_or(0.0, |c| c.lidar_range_m),
        first.map_or(String::new(), |c| serde_json::to_string(&c.comm).unwrap_or_default()),
        manifest.seeds,
        first.map_or(0.0, |c| c.coverage_target * 100.0),
        TUNING_SEEDS.start,
        TUNING_SEEDS.end - 1,
        inp.records.len(),
        if inp.records.iter().all(|r| r.row.finished) {
            "finished"
        } else {
            "did **not** finish — see the table"
        },
    );
    let _ = writeln!(
        md,
        "**Reading a comparison.** Every change is the {} — A − B over B, so −5 % means A needs 5 % fewer steps \
         than B. Both strategies of a seed start in the same cell, so each comparison uses the per-seed \
         differences (*pairs*: seeds present for both). The 95 % interval of the mean change is the paired t \
         interval; that of the change of the worst-25 % mean (the mean of each strategy's slowest ⌈n/4⌉ trials) \
         is a paired bootstrap over seeds ({BOOTSTRAP_RESAMPLES} resamples, fixed ChaCha8 seed, expanded percentile \
         interval). \
         *faster* / *slower* means the whole interval is below / above zero; *no clear difference* means it \
         contains zero. *won / lost / tied* counts the seeds on which A finished sooner / later / at the same \
         step. Details: [`statistics.md`](statistics.md).\n",
        crate::stats::paired::SIGN_CONVENTION
    );
    let trial_s: f64 = inp.records.iter().map(|r| r.row.wall_s).sum();
    let _ = writeln!(
        md,
        "The trials took {trial_s:.0} s of wall time added up over trials (`wall_s` in `summary.csv`); \
         `mace run` spreads them over every core. Timings of the whole experiment are in \
         [`performance.md`](performance.md).\n"
    );

    // Fig. 3 table.
    let _ = writeln!(md, "## Finish steps (Fig. 3)\n");
    let _ =
        writeln!(md, "| map | strategy | finished | mean | min | max | std | mean of worst 25 % |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for m in inp.stats {
        for (s, f) in &m.strategies {
            let _ = writeln!(
                md,
                "| {} | {} | {}/{} | {} | {} | {} | {} | {} |",
                m.map,
                label(*s),
                f.n_finished,
                f.n,
                fmt_steps(f.mean),
                fmt_steps(f.min),
                fmt_steps(f.max),
                fmt_steps(f.std),
                fmt_steps(f.worst25_mean)
            );
        }
    }
    let _ = writeln!(md, "\n### Paired comparisons, seeds {seeds}\n");
    let _ = writeln!(md, "{}.\n", comparison_caption("the strategy in *against*"));
    comparison_table(&mut md, inp.stats, &pairs, false);
    let _ = writeln!(md);
    for m in inp.stats {
        let sentences: Vec<String> = pairs
            .iter()
            .filter_map(|&(a, b)| {
                let c = m.comparison(a, b)?;
                Some(format!(
                    "{} {} {} on the mean ({}) and {} it on the worst 25 % of starts ({})",
                    label(a),
                    relation(c.mean.verdict),
                    label(b),
                    change_text(&c.mean),
                    relation(c.worst25.verdict),
                    change_text(&c.worst25),
                ))
            })
            .collect();
        if !sentences.is_empty() {
            let _ = writeln!(md, "- **{}**: {}.", m.map, sentences.join("; "));
        }
    }
    if let Some(s20) = inp.stats20 {
        let _ = writeln!(
            md,
            "\n### The paper's protocol: seeds {}–{} of the same run\n",
            manifest.seed_base,
            manifest.seed_base + PAPER_SEEDS - 1
        );
        let _ = writeln!(
            md,
            "The paper used 20 seeds. The same comparisons on the first 20 seeds of this run (no second run), with \
             the paper's figure for MACE against Opportunistic; with 20 pairs the intervals are about √5 ≈ 2.2 \
             times as wide as with 100. {}.\n",
            comparison_caption("the strategy in *against*")
        );
        comparison_table(&mut md, s20, &pairs, true);
    }
    let _ = writeln!(md);
    for m in &manifest.maps {
        let _ = writeln!(md, "![Finish steps on {0}]({FIGURES_DIR}/{FINISH_STEM}_{0}.png)", m.name);
    }
    bounds_section(&mut md, inp.stats, &compared, &seeds);

    coverage_section(&mut md, inp);
    connectivity_section(&mut md, inp.conn);
    windows_section(&mut md, inp);
    side_by_side(&mut md, inp);
    where_the_time_goes(&mut md, inp, &pairs);
    if let Some(ab) = inp.ablation {
        ablation_section(&mut md, inp, ab);
    }

    let _ = writeln!(md, "\n## Tuning\n");
    let _ = writeln!(
        md,
        "The configs in [`configs/`](../configs/) were chosen by runs on seeds {}–{}, never on the reported \
         seeds {seeds}: the sweep varied `windows.interval_steps` (Δc), `windows.lookahead_steps` (δ) and \
         `windows.missed_limit`; Δc is shared with Rendezvous (it sets both the MACE window interval and the \
         Rendezvous meeting interval), and everything else (exploration weights, sensing, radii) is the size-scaled \
         default, the same for all strategies. The per-map choices and the sweep are recorded in \
         [`docs/tuning.md`](tuning.md).",
        TUNING_SEEDS.start,
        TUNING_SEEDS.end - 1
    );
    md
}

/// A captured share and its interval as a table cell: `34 % [12 %, 55 %]`, or why none is
/// given.
fn share_cell(m: &MapStats, s: Strategy) -> String {
    match m.share(s) {
        Some(c) if c.share.is_finite() => {
            format!("{} {}", fmt_share(c.share), fmt_share_interval(c.ci))
        }
        Some(_) => "— (no clear gain)".to_string(),
        None => "—".to_string(),
    }
}

/// The information bounds: perfect and no communication against Opportunistic, the gain
/// there is to capture, and each strategy's captured share of it.
fn bounds_section(md: &mut String, stats: &[MapStats], compared: &[Strategy], seeds: &str) {
    let (perfect, none, opp) = (Strategy::PerfectComm, Strategy::NoComm, Strategy::Opportunistic);
    if !stats.iter().any(|m| m.comparison(perfect, opp).is_some()) {
        return;
    }
    let _ = writeln!(md, "\n## What communication is worth: the information bounds\n");
    let _ = writeln!(
        md,
        "Two reference conditions run on the same maps and seeds, paired like any strategy, each with the \
         default exploration (the frontier and region planning all strategies share): *{}* (`{}`: every robot \
         linked to every other at every step, whatever the walls) and *{}* (`{}`: no link after the start). \
         They bound what any communication strategy can win or lose. A strategy's **captured share** of the \
         gain is `(T_Opportunistic − T_strategy) / (T_Opportunistic − T_perfect)` with `T` the mean finish \
         step on seeds {seeds}: 100 % is as fast as perfect communication, 0 % is Opportunistic, below 0 is \
         slower than Opportunistic. Its 95 % interval is a paired bootstrap over seeds ({BOOTSTRAP_RESAMPLES} \
         resamples, the same seeds for all three, expanded percentile); no share is given where perfect \
         communication is not clearly faster than Opportunistic. Details: [`statistics.md`](statistics.md).\n",
        label(perfect),
        perfect.name(),
        label(none),
        none.name(),
    );
    let others: Vec<Strategy> = compared.iter().copied().filter(|&s| s != opp).collect();
    let _ = write!(
        md,
        "| map | Opportunistic, mean | {} vs Opportunistic | {} vs Opportunistic | {} vs {} | gain to capture, steps |",
        label(perfect),
        label(none),
        label(none),
        label(perfect)
    );
    for s in &others {
        let _ = write!(md, " captured share, {} |", label(*s));
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|{}", "---|".repeat(6 + others.len()));
    let cell = |m: &MapStats, a, b| {
        m.comparison(a, b).map_or("—".to_string(), |c| {
            format!(
                "{} {} {}",
                fmt_pct(c.mean.pct),
                fmt_pct_interval(c.mean.ci_pct),
                c.mean.verdict.as_str()
            )
        })
    };
    for m in stats {
        let Some(gain) = m.comparison(perfect, opp) else { continue };
        let _ = write!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            m.map,
            fmt_steps(gain.mean.b),
            cell(m, perfect, opp),
            cell(m, none, opp),
            cell(m, none, perfect),
            fmt_steps(-gain.mean.steps),
        );
        for &s in &others {
            let _ = write!(md, " {} |", share_cell(m, s));
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md);
    for m in stats {
        let Some(gain) = m.comparison(perfect, opp) else { continue };
        let mut sentence = format!(
            "- **{}**: {} {} Opportunistic ({})",
            m.map,
            label(perfect),
            relation(gain.mean.verdict),
            change_text(&gain.mean)
        );
        if let Some(c) = m.comparison(none, perfect) {
            let _ = write!(
                sentence,
                "; {} {} {} ({})",
                label(none),
                relation(c.mean.verdict),
                label(perfect),
                change_text(&c.mean)
            );
        }
        let shares: Vec<String> = others
            .iter()
            .filter_map(|&s| {
                let c = m.share(s)?;
                c.share.is_finite().then(|| {
                    format!(
                        "{} captures {} of the gain ({})",
                        label(s),
                        fmt_share(c.share),
                        interval_words(c.ci)
                    )
                })
            })
            .collect();
        if !shares.is_empty() {
            let _ = write!(sentence, "; {}", shares.join(", "));
        }
        let _ = writeln!(md, "{sentence}.");
    }
}

/// `95 % interval [12%, 55%]`, or that the interval could not be bounded.
fn interval_words(ci: (f64, f64)) -> String {
    if ci.0.is_finite() && ci.1.is_finite() {
        format!("95 % interval {}", fmt_share_interval(ci))
    } else {
        "no finite interval".to_string()
    }
}

/// Whether `s` is a variant of MACE: neither one of the paper's three nor a reference
/// condition.
fn is_variant(s: Strategy) -> bool {
    !Strategy::ALL.contains(&s) && !Strategy::BOUNDS.contains(&s)
}

/// The pairs of the ablation table: each variant against paper MACE, Opportunistic and
/// Rendezvous.
fn ablation_pairs(strategies: &[Strategy]) -> Vec<(Strategy, Strategy)> {
    let variants = strategies.iter().filter(|s| is_variant(**s));
    variants.flat_map(|&v| Strategy::ALL.map(|b| (v, b))).collect()
}

/// Mean exchanges per trial of `s` on `map`.
fn exchanges_per_trial(records: &[TrialRecord], map: &str, s: Strategy) -> Option<f64> {
    let mine: Vec<f64> = records
        .iter()
        .filter(|r| r.row.key.map == map && r.row.key.strategy == s)
        .map(|r| r.row.comm.exchanges as f64)
        .collect();
    (!mine.is_empty()).then(|| mine.iter().sum::<f64>() / mine.len() as f64)
}

/// Share of `s`'s unforced windows on `map` that both robots pursued.
fn both_pursuing(
    windows: Option<&WindowData>,
    map: &str,
    s: Strategy,
    records: &[&TrialRecord],
) -> Option<f64> {
    let w = windows?.summaries(map, &[s], records).pop()?.1;
    let g = w.groups.iter().find(|(g, _)| *g == Group::Unforced)?;
    Some(g.1.pursuit_shares()[2])
}

fn ablation_section(md: &mut String, inp: &ReportInputs<'_>, ab: &Ablation) {
    let pairs = ablation_pairs(&ab.strategies);
    let refs: Vec<&TrialRecord> = ab.records.iter().collect();
    let variant_trials: Vec<&TrialRecord> =
        refs.iter().copied().filter(|r| is_variant(r.row.key.strategy)).collect();
    let _ = writeln!(md, "\n## Ablation: variants of MACE\n");
    let _ = writeln!(
        md,
        "`mace experiment --ablation` runs each MACE variant alone, their combination and the value-weighed \
         pursuit on the same maps and seeds as above (run directory `<out>/ablation`), each paired with the \
         paper's three on the same seeds. The variants' mechanisms and parameters are in \
         [`strategies.md`](strategies.md) and [`config.md`](config.md); they were chosen on seeds {}–{} only \
         ([`tuning-by-hand.md`](tuning-by-hand.md)). \
         {} of the variants' {} trials finished.\n",
        TUNING_SEEDS.start,
        TUNING_SEEDS.end - 1,
        variant_trials.iter().filter(|r| r.row.finished).count(),
        variant_trials.len()
    );
    for &s in ab.strategies.iter().filter(|s| is_variant(**s)) {
        let _ = writeln!(md, "- **{}** (`{}`): {}.", label(s), s.name(), s.description());
    }
    let _ = writeln!(md, "\n{}.\n", comparison_caption("the strategy in *against*"));
    comparison_table(md, &ab.stats, &pairs, false);
    let shown: Vec<Strategy> = ab
        .strategies
        .iter()
        .copied()
        .filter(|s| ![Strategy::Opportunistic, Strategy::PerfectComm, Strategy::NoComm].contains(s))
        .collect();
    if ab.stats.iter().any(|m| !m.shares.is_empty()) {
        let _ = writeln!(md, "\n### Captured share of the perfect-communication gain\n");
        let _ = writeln!(
            md,
            "Each strategy's `(T_Opportunistic − T_strategy) / (T_Opportunistic − T_perfect)` on the same seeds, \
             with its 95 % paired-bootstrap interval (see *What communication is worth* above).\n"
        );
        let names: Vec<&str> = shown.iter().map(|s| label(*s)).collect();
        let _ = writeln!(md, "| map | {} |", names.join(" | "));
        let _ = writeln!(md, "|---|{}", "---|".repeat(shown.len()));
        for m in &ab.stats {
            let cells: Vec<String> = shown.iter().map(|&s| share_cell(m, s)).collect();
            let _ = writeln!(md, "| {} | {} |", m.map, cells.join(" | "));
        }
    }
    let combo = Strategy::by_name("mace-adaptive");
    if let Some(c) = combo {
        let _ = writeln!(md, "\n### The combination against the targets\n");
        let _ = writeln!(
            md,
            "Targets: both robots pursue at least 30 % of its unforced windows; more exchanges per trial than \
             Opportunistic; faster than Opportunistic with the whole interval below 0; not slower than \
             Rendezvous (interval not wholly above 0).\n"
        );
        let _ = writeln!(
            md,
            "| map | both pursuing, {0} | both pursuing, MACE | exchanges / trial, {0} | exchanges / trial, Opportunistic | vs Opportunistic | vs Rendezvous |",
            label(c)
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|");
        for m in &ab.stats {
            let share = |w: Option<&WindowData>, s| {
                both_pursuing(w, &m.map, s, &refs)
                    .map_or("—".to_string(), |v| format!("{:.0} %", 100.0 * v))
            };
            let ex = |s| {
                exchanges_per_trial(&ab.records, &m.map, s)
                    .map_or("—".to_string(), |v| format!("{v:.1}"))
            };
            let verdict = |b| {
                m.comparison(c, b).map_or("—".to_string(), |x| {
                    format!("{} ({})", x.mean.verdict.as_str(), fmt_pct_interval(x.mean.ci_pct))
                })
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} |",
                m.map,
                share(ab.windows.as_ref(), c),
                share(inp.windows, Strategy::Mace),
                ex(c),
                ex(Strategy::Opportunistic),
                verdict(Strategy::Opportunistic),
                verdict(Strategy::Rendezvous),
            );
        }
    }
    let _ = writeln!(md, "\n### Windows per variant\n");
    let _ = writeln!(md, "From the two runs' `windows.csv`, paper MACE first.\n\n{TABLE_NOTE}\n");
    for m in &inp.manifest.maps {
        let mut labelled: Vec<(String, _)> = Vec::new();
        if let Some(w) = inp.windows {
            labelled.extend(
                w.summaries(&m.name, &[Strategy::Mace], inp.records)
                    .into_iter()
                    .map(|(s, sw)| (label(s).to_string(), sw)),
            );
        }
        if let Some(w) = &ab.windows {
            labelled.extend(
                w.summaries(&m.name, &ab.strategies, &refs)
                    .into_iter()
                    .map(|(s, sw)| (label(s).to_string(), sw)),
            );
        }
        if labelled.is_empty() {
            continue;
        }
        let _ = writeln!(md, "#### {}\n", m.name);
        let _ = writeln!(md, "{}", markdown_table(budget_m(inp.manifest, &m.name), &labelled));
    }
}

fn coverage_section(md: &mut String, inp: &ReportInputs<'_>) {
    let strategies = &inp.manifest.strategies;
    let _ = writeln!(md, "\n## Global and shared coverage over time (Fig. 4)\n");
    let _ = writeln!(
        md,
        "Mean over trials (a finished trial keeps its final value), ±1 std shaded; each figure's time axis \
         ends where every mean curve has settled (the figure says where the last trial ended).\n"
    );
    let names: Vec<&str> = strategies.iter().map(|s| label(*s)).collect();
    let has_rendezvous = strategies.contains(&Strategy::Rendezvous);
    let _ = write!(md, "| map | steps to 50 % / 90 % shared coverage: {} |", names.join(" | "));
    if has_rendezvous {
        let _ =
            write!(md, " Rendezvous leads shared coverage | Rendezvous trails global coverage |");
    }
    let _ = writeln!(md);
    let cols = 1 + names.len() + if has_rendezvous { 2 } else { 0 };
    let _ = writeln!(md, "|{}", "---|".repeat(cols));
    let mut claims = Vec::new();
    for m in &inp.manifest.maps {
        let bands: Vec<(Strategy, CoverageBand)> = strategies
            .iter()
            .map(|&s| (s, report::coverage_band(inp.records, &m.name, s)))
            .collect();
        let cells: Vec<String> = bands
            .iter()
            .map(|(_, b)| {
                let f = |l: f64| first_step_at(b, l).map_or("—".to_string(), |v| v.to_string());
                format!("{} / {}", f(0.5), f(0.9))
            })
            .collect();
        let _ = write!(md, "| {} | {} |", m.name, cells.join(" | "));
        if has_rendezvous {
            let lead = lead_fraction(&bands, Strategy::Rendezvous, |b, k| b.shared_mean[k]);
            let trail = lead_fraction(&bands, Strategy::Rendezvous, |b, k| -b.global_mean[k]);
            claims.push((lead, trail));
            let _ = write!(
                md,
                " {:.0} % of the time | {:.0} % of the time |",
                lead * 100.0,
                trail * 100.0
            );
        }
        let _ = writeln!(md);
    }
    if has_rendezvous {
        let _ = writeln!(
            md,
            "\n(\"Leads\" and \"trails\": share of the steps up to the shortest mean curve at which Rendezvous's \
             mean is above, respectively below, both other strategies' of the paper's three.)"
        );
    }
    let _ = writeln!(md);
    for m in &inp.manifest.maps {
        let _ = writeln!(
            md,
            "![Coverage over time on {0}]({FIGURES_DIR}/{COVERAGE_STEM}_{0}.png)",
            m.name
        );
    }
}

fn connectivity_section(md: &mut String, conn: &[Connectivity]) {
    let _ = writeln!(md, "\n## Map connectivity (Figs. 5 and 6)\n");
    let _ = writeln!(
        md,
        "On the true map's planning graphs (lattice spacing from each map's config): current-flow betweenness \
         of every `G_move` edge (unit conductances, normalised as networkx's \
         `edge_current_flow_betweenness_centrality(normalized=True)`), the mean of the top 5 %, and \
         `P_encounter = |E_comm| / C(|V|, 2)`. `mace analyze --map NAME` prints the same figures. Each map's \
         figure has its own colour scale (its colour bar gives the values).\n"
    );
    let _ = writeln!(
        md,
        "| map | free cells | \\|V\\| | \\|E_move\\| | \\|E_comm\\| | top-5 % CFB mean | P_encounter |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for c in conn {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.4} | {:.4} |",
            c.map,
            c.free_cells,
            c.vertices,
            c.move_edges,
            c.comm_edges,
            c.cfb_top_mean,
            c.p_encounter
        );
    }
    let _ = writeln!(md);
    for c in conn {
        let _ = writeln!(
            md,
            "![Top 5 % CFB edges on {0}]({FIGURES_DIR}/{1}_{0}.png)",
            c.map,
            plots::CFB_MAP_STEM
        );
    }
    let _ = writeln!(
        md,
        "\n![Top-5 % CFB mean against P_encounter]({FIGURES_DIR}/{}.png)\n",
        plots::CFB_SCATTER_STEM
    );
}

/// The lookahead budget `δ × speed` of `map`, metres.
fn budget_m(manifest: &Manifest, map: &str) -> Option<f64> {
    let c = &manifest.maps.iter().find(|m| m.name == map)?.config;
    Some(c.windows.lookahead_steps as f64 * c.speed_m_per_step)
}

fn windows_section(md: &mut String, inp: &ReportInputs<'_>) {
    let _ = writeln!(md, "## Communication windows and meetings\n");
    let Some(w) = inp.windows else {
        let _ = writeln!(
            md,
            "The run directory has no `windows.csv` (made before the file existed, or without MACE or \
             Rendezvous trials), so there is no window table.\n"
        );
        return;
    };
    let _ = writeln!(
        md,
        "From `windows.csv` (one row per window or meeting): per map and strategy, unforced windows, \
         mandatory rendezvous (*forced windows*) and team meetings separately.\n\n{TABLE_NOTE}\n"
    );
    for m in &inp.manifest.maps {
        let summaries = w.summaries(&m.name, &inp.manifest.strategies, inp.records);
        if summaries.is_empty() {
            continue;
        }
        let labelled: Vec<(String, _)> =
            summaries.into_iter().map(|(s, sw)| (label(s).to_string(), sw)).collect();
        let _ = writeln!(md, "### {}\n", m.name);
        let _ = writeln!(md, "{}", markdown_table(budget_m(inp.manifest, &m.name), &labelled));
        let _ = writeln!(
            md,
            "![Window outcomes on {0}]({FIGURES_DIR}/{WINDOWS_STEM}_{0}.png)\n",
            m.name
        );
    }
}

fn side_by_side(md: &mut String, inp: &ReportInputs<'_>) {
    let stats = inp.stats;
    let conn = inp.conn;
    let _ = writeln!(md, "## Side by side with the paper (SPEC §10)\n");
    let _ = writeln!(
        md,
        "Changes in finish time, negative = faster; verdicts at 95 % on seeds {}–{}.\n",
        inp.manifest.seed_base,
        inp.manifest.seed_base + inp.manifest.seeds - 1
    );
    let _ = writeln!(md, "| the paper reports | here |");
    let _ = writeln!(md, "|---|---|");
    let mace = Strategy::Mace;
    // The largest reduction of MACE's mean against either baseline.
    let best = stats
        .iter()
        .flat_map(|m| {
            [Strategy::Opportunistic, Strategy::Rendezvous]
                .into_iter()
                .filter_map(move |b| m.comparison(mace, b).map(|c| (m.map.as_str(), b, c)))
        })
        .min_by(|x, y| x.2.mean.pct.total_cmp(&y.2.mean.pct));
    let best_text = best.map_or("—".to_string(), |(map, b, c)| {
        format!(
            "largest MACE change of the mean against a baseline: {} against {} on {map} ({})",
            change_text(&c.mean),
            label(b),
            c.mean.verdict.as_str()
        )
    });
    let _ = writeln!(
        md,
        "| exploration time reduced by up to 23 % against the baselines | {best_text} |"
    );
    for m in stats {
        let (Some(p), Some(c)) =
            (paper_change(&m.map), m.comparison(mace, Strategy::Opportunistic))
        else {
            continue;
        };
        let (lo, hi) = c.mean.ci_pct;
        let inside = if lo <= p && p <= hi { "inside" } else { "outside" };
        let _ = writeln!(
            md,
            "| {}: MACE {} against Opportunistic (mean) | {} ({}); the paper's figure is {inside} the interval |",
            m.map,
            fmt_pct(p),
            change_text(&c.mean),
            c.mean.verdict.as_str()
        );
    }
    // How much further below the mean change the worst-25 % change is (points; positive:
    // MACE's advantage is larger on the slowest starts).
    let widen = stats
        .iter()
        .filter_map(|m| m.comparison(mace, Strategy::Opportunistic).map(|c| (m, c)))
        .map(|(m, c)| (m.map.as_str(), c.mean.pct - c.worst25.pct, c.worst25.verdict))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let widen_text = widen.map_or("—".to_string(), |(map, w, v)| {
        format!(
            "largest widening: {w:+.1} points ({map}; worst-25 % verdict there: {})",
            v.as_str()
        )
    });
    let _ = writeln!(
        md,
        "| on the worst 25 % the gap to Opportunistic widens by up to 13.6 points | {widen_text} |"
    );
    if inp.manifest.strategies.contains(&Strategy::Rendezvous) {
        let (mut leads, mut trails) = (0, 0);
        for m in &inp.manifest.maps {
            let bands: Vec<(Strategy, CoverageBand)> = inp
                .manifest
                .strategies
                .iter()
                .map(|&s| (s, report::coverage_band(inp.records, &m.name, s)))
                .collect();
            leads += usize::from(
                lead_fraction(&bands, Strategy::Rendezvous, |b, k| b.shared_mean[k]) > 0.5,
            );
            trails += usize::from(
                lead_fraction(&bands, Strategy::Rendezvous, |b, k| -b.global_mean[k]) > 0.5,
            );
        }
        let _ = writeln!(
            md,
            "| Rendezvous leads in shared knowledge for most of a trial but lags in global knowledge | leads shared coverage most of the time on {leads} of {} maps; trails global coverage most of the time on {trails} |",
            inp.manifest.maps.len()
        );
    }
    let lowest_p = conn
        .iter()
        .min_by(|a, b| a.p_encounter.total_cmp(&b.p_encounter))
        .map_or("—", |c| c.map.as_str());
    let highest_cfb = conn
        .iter()
        .max_by(|a, b| a.cfb_top_mean.total_cmp(&b.cfb_top_mean))
        .map_or("—", |c| c.map.as_str());
    let _ = writeln!(md, "| urban has the lowest P_encounter | lowest: {lowest_p} |");
    let _ = writeln!(
        md,
        "| the original tunnels have the highest top-5 % CFB | highest: {highest_cfb} |\n"
    );
}

fn where_the_time_goes(md: &mut String, inp: &ReportInputs<'_>, pairs: &[(Strategy, Strategy)]) {
    let strategies = &inp.manifest.strategies;
    let _ = writeln!(md, "## Where the time goes\n");
    let _ = writeln!(
        md,
        "Per trial, mean over seeds. *Heading for teammates* counts robot-steps with a MACE detour or \
         corridor target or a Rendezvous return; \
         *waiting* counts robot-steps standing at a corridor or meeting point; *redundant* counts cells a \
         robot sensed although a teammate already knew them, per explorable cell.\n"
    );
    let _ = writeln!(
        md,
        "| map | strategy | robot-steps | heading for teammates | waiting | redundant cells / explorable | link-ups | windows successful / scheduled | forced rendezvous | meetings |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    let free =
        |map: &str| inp.conn.iter().find(|c| c.map == map).map_or(1.0, |c| c.free_cells as f64);
    for m in &inp.manifest.maps {
        for &s in strategies {
            let e = effort(inp.records, &m.name, s);
            let _ = writeln!(
                md,
                "| {} | {} | {:.0} | {:.1} % | {:.1} % | {:.2} | {:.0} | {:.0} / {:.0} | {:.1} | {:.1} |",
                m.name,
                label(s),
                e.robot_steps,
                100.0 * e.travel / e.robot_steps.max(1.0),
                100.0 * e.wait / e.robot_steps.max(1.0),
                e.redundant / free(&m.name),
                e.link_ups,
                e.successful,
                e.scheduled,
                e.forced,
                e.meetings
            );
        }
    }
    let _ = writeln!(md);
    let opp = Strategy::Opportunistic;
    for m in inp.stats {
        for &s in strategies.iter().filter(|&&s| s != opp) {
            let e = effort(inp.records, &m.map, s);
            let Some(c) = m.comparison(s, opp) else { continue };
            if e.scheduled <= 0.0 {
                continue;
            }
            let o = effort(inp.records, &m.map, opp);
            let spent = 100.0 * (e.travel + e.wait) / e.robot_steps.max(1.0);
            let redundant = 100.0 * (e.redundant - o.redundant) / o.redundant.max(1.0);
            // Each window has two robots that may go for it.
            let attempted = 100.0 * e.attended / (2.0 * e.scheduled).max(1.0);
            let succeeded = 100.0 * e.successful / e.scheduled.max(1.0);
            let _ = writeln!(
                md,
                "- **{}**: {} {} Opportunistic on the mean ({}) and {} it on the worst 25 % of starts ({}). \
                 {succeeded:.0} % of its windows succeed ({:.0} of {:.0} per trial) and its robots went to the \
                 corridor for {attempted:.0} % of the windows they had; heading for and waiting on teammates takes \
                 {spent:.0} % of its robot-steps ({:.1} forced rendezvous per trial); its redundantly sensed cells \
                 differ by {:+.0} % from Opportunistic's.",
                m.map,
                label(s),
                relation(c.mean.verdict),
                change_text(&c.mean),
                relation(c.worst25.verdict),
                change_text(&c.worst25),
                e.successful,
                e.scheduled,
                e.forced,
                redundant,
            );
        }
    }

    let _ = writeln!(md, "\n**Reading the numbers.**");
    for &(a, b) in pairs {
        let list = |v: Verdict, worst: bool| {
            if worst {
                maps_with(inp.stats, (a, b), v, |c| &c.worst25)
            } else {
                maps_with(inp.stats, (a, b), v, |c| &c.mean)
            }
        };
        let _ = writeln!(
            md,
            "- {} against {}, mean: faster on {}; slower on {}; no clear difference on {}. Worst 25 %: faster on {}; \
             slower on {}; no clear difference on {}.",
            label(a),
            label(b),
            list(Verdict::Faster, false),
            list(Verdict::Slower, false),
            list(Verdict::NoClearDifference, false),
            list(Verdict::Faster, true),
            list(Verdict::Slower, true),
            list(Verdict::NoClearDifference, true),
        );
    }
    // What the windows did, from windows.csv: the facts behind the mechanism.
    if let Some(w) = inp.windows {
        for m in &inp.manifest.maps {
            for (s, sw) in w.summaries(&m.name, strategies, inp.records) {
                let Some((_, g)) = sw.groups.iter().find(|(g, _)| *g == Group::Unforced) else {
                    continue;
                };
                let shares = g.pursuit_shares();
                let explore = sw
                    .explore
                    .and_then(|e| (e.steps > 0).then(|| e.new_cells as f64 / e.steps as f64));
                let _ = writeln!(
                    md,
                    "- {} on {}: both robots pursued {:.0} % of its {} unforced windows and neither {:.0} %; \
                     when a window opened the median robot was {} from the corridor against a lookahead budget of {}; \
                     legs towards a corridor sensed {} new cells per robot-step against {} on exploration legs.",
                    label(s),
                    m.name,
                    100.0 * shares[Pursuit::All as usize],
                    g.count,
                    100.0 * shares[Pursuit::None as usize],
                    g.median_dist_at_open_m.map_or("—".to_string(), |d| format!("{d:.0} m")),
                    budget_m(inp.manifest, &m.name)
                        .map_or("—".to_string(), |b| format!("{b:.0} m")),
                    g.new_cells_per_travel_step().map_or("—".to_string(), |v| format!("{v:.2}")),
                    explore.map_or("—".to_string(), |v| format!("{v:.2}")),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::run::manifest::{FORMAT_VERSION, LogDetail, MapEntry};
    use crate::commands::run::report::tests::records;
    use crate::stats;

    pub(crate) fn manifest(seeds: u64) -> Manifest {
        Manifest {
            format: FORMAT_VERSION,
            command: "mace experiment".into(),
            maps: vec![MapEntry {
                name: "maze".into(),
                spec: "maze".into(),
                source: "test".into(),
                cells: [10, 10],
                resolution_m: 1.0,
                truth_fnv1a64: "0".into(),
                config_source: "test".into(),
                config_layers: Vec::new(),
                config: mace_sim::SimConfig::default(),
            }],
            seed_base: 0,
            seeds,
            strategies: Strategy::ALL.to_vec(),
            log: LogDetail::None,
            shard: None,
            trials: seeds as usize * 3,
            merged_from: Vec::new(),
        }
    }

    fn report(windows: Option<&WindowData>) -> (String, Vec<MapStats>) {
        report_of(records(), windows, false)
    }

    /// The report of `recs` (seeds 0..3 of `maze`); with `paper`, the same statistics stand
    /// in for the 20-seed table.
    fn report_of(
        recs: Vec<TrialRecord>,
        windows: Option<&WindowData>,
        paper: bool,
    ) -> (String, Vec<MapStats>) {
        let refs: Vec<&TrialRecord> = recs.iter().collect();
        let stats = report::finish_stats(&["maze".into()], &Strategy::ALL, &refs);
        let m = manifest(4);
        let md = results_markdown(&ReportInputs {
            manifest: &m,
            stats: &stats,
            stats20: paper.then_some(stats.as_slice()),
            records: &refs,
            conn: &[],
            windows,
            ablation: None,
        });
        (md, stats)
    }

    /// The bounds section: perfect and no communication against Opportunistic and the
    /// captured shares by hand (the numbers of `report::tests`), and the paired tables
    /// leave the reference conditions to it.
    #[test]
    fn the_bounds_section_reports_the_gain_and_the_captured_shares() {
        let mut recs = records();
        for (seed, (p, n)) in [(90, 230), (95, 240), (80, 210), (105, 250)].into_iter().enumerate()
        {
            let rec = crate::commands::run::report::tests::record;
            recs.push(rec("maze", Strategy::PerfectComm, seed as u64, p));
            recs.push(rec("maze", Strategy::NoComm, seed as u64, n));
        }
        let refs: Vec<&TrialRecord> = recs.iter().collect();
        let all = crate::commands::run::DEFAULT_STRATEGIES;
        let stats = report::finish_stats(&["maze".into()], &all, &refs);
        let mut m = manifest(4);
        m.strategies = all.to_vec();
        let md = results_markdown(&ReportInputs {
            manifest: &m,
            stats: &stats,
            stats20: None,
            records: &refs,
            conn: &[],
            windows: None,
            ablation: None,
        });
        assert!(md.contains("## What communication is worth: the information bounds"), "{md}");
        let row = md.lines().find(|l| l.starts_with("| maze | 112 |")).expect("the bounds row");
        // Gain 112.5 − 92.5 = 20 steps; MACE 0.375 → 38 %, Rendezvous −0.8125 → −81 %.
        assert!(row.contains("| 20 |"), "{row}");
        assert!(row.contains("38%") && row.contains("-81%"), "{row}");
        assert!(md.contains("MACE captures 38% of the gain"), "{md}");
        let paired: Vec<&str> = md
            .lines()
            .skip_while(|l| !l.starts_with("### Paired comparisons"))
            .take_while(|l| !l.starts_with("## What communication"))
            .filter(|l| l.starts_with("| maze"))
            .collect();
        assert!(!paired.is_empty());
        assert!(
            paired.iter().all(|l| !l.contains("Perfect comm") && !l.contains("No comm")),
            "{paired:?}"
        );
    }

    /// The ablation section: every variant paired with the paper's three, the targets of
    /// the combination, and the window tables.
    #[test]
    fn the_ablation_section_compares_each_variant_with_the_papers_three() {
        let mut recs = records();
        let opportunistic = [110, 115, 100, 125];
        let mut ablation = Vec::new();
        for (k, s) in super::super::ablation_strategies().into_iter().enumerate() {
            for (seed, &n) in opportunistic.iter().enumerate() {
                // mace-anchor 1 step slower than Opportunistic on seed 0 only; every later
                // variant clearly faster.
                let steps = if k == 0 { n + u64::from(seed == 0) } else { n - 20 - seed as u64 };
                let mut r =
                    crate::commands::run::report::tests::record("maze", s, seed as u64, steps);
                r.row.comm.exchanges = 7;
                ablation.push(r);
            }
        }
        recs.extend(ablation);
        let refs: Vec<&TrialRecord> = recs.iter().collect();
        let mut strategies = Strategy::ALL.to_vec();
        strategies.extend(super::super::ablation_strategies());
        let stats = report::finish_stats(&["maze".into()], &strategies, &refs);
        let ab = Ablation { strategies, stats, records: recs.clone(), windows: None };
        let main: Vec<&TrialRecord> =
            recs.iter().filter(|r| Strategy::ALL.contains(&r.row.key.strategy)).collect();
        let main_stats = report::finish_stats(&["maze".into()], &Strategy::ALL, &main);
        let m = manifest(4);
        let md = results_markdown(&ReportInputs {
            manifest: &m,
            stats: &main_stats,
            stats20: None,
            records: &main,
            conn: &[],
            windows: None,
            ablation: Some(&ab),
        });
        assert!(md.contains("## Ablation: variants of MACE"), "{md}");
        for name in super::super::ABLATION {
            let s = Strategy::by_name(name).unwrap();
            for b in Strategy::ALL {
                let row = format!("| maze | {} | {} |", s.label(), b.label());
                assert!(md.contains(&row), "no row `{row}`: {md}");
            }
        }
        let row = |a: &str, b: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("| maze | {a} | {b} |")))
                .unwrap_or_else(|| panic!("{md}"))
                .to_string()
        };
        assert_eq!(cell(&row("MACE-adaptive", "Opportunistic"), 8), "faster");
        assert_eq!(cell(&row("MACE-anchor", "Opportunistic"), 8), "no clear difference");
        let targets = md
            .lines()
            .skip_while(|l| !l.starts_with("### The combination against the targets"))
            .find(|l| l.starts_with("| maze |"))
            .unwrap_or_else(|| panic!("{md}"));
        assert_eq!(cell(targets, 3), "7.0", "exchanges per trial: {targets}");
        assert!(cell(targets, 5).starts_with("faster"), "{targets}");
    }

    /// The cell of `line` (a markdown table row) at column `k`.
    fn cell(line: &str, k: usize) -> String {
        line.split('|').nth(k + 1).unwrap_or("").trim().to_string()
    }

    #[test]
    fn aggregate_terminal_and_results_agree_in_sign_and_value() {
        let (md, stats) = report(None);
        // results.md: MACE against Opportunistic.
        let row = md
            .lines()
            .find(|l| l.starts_with("| maze | MACE | Opportunistic |"))
            .unwrap_or_else(|| panic!("{md}"));
        let (md_pct, md_ci, md_verdict) = (cell(row, 4), cell(row, 6), cell(row, 8));
        assert_eq!((md_pct.as_str(), md_verdict.as_str()), ("-6.7%", "faster"), "{row}");
        // The terminal.
        let mut out = Vec::new();
        report::print_tables(&mut out, &stats).unwrap();
        let terminal = String::from_utf8(out).unwrap();
        let line = terminal
            .lines()
            .find(|l| l.starts_with("MACE ") && l.contains('%'))
            .unwrap_or_else(|| panic!("{terminal}"));
        for want in [&md_pct, &md_ci, &md_verdict] {
            assert!(line.contains(want.as_str()), "terminal lacks {want}: {line}");
        }
        // aggregate.csv: the same numbers before rounding, same sign.
        let dir = std::env::temp_dir().join(format!("mace-results-agree-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        report::write_aggregate(&dir, &stats).unwrap();
        let mut reader = csv::Reader::from_path(dir.join(report::AGGREGATE_FILE)).unwrap();
        let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        let rec = reader.records().next().unwrap().unwrap();
        let col = |name: &str| rec[header.iter().position(|h| h == name).unwrap()].to_string();
        let pct: f64 = col("mean_change_vs_opportunistic_pct").parse().unwrap();
        let lo: f64 = col("mean_change_vs_opportunistic_ci_low_pct").parse().unwrap();
        let hi: f64 = col("mean_change_vs_opportunistic_ci_high_pct").parse().unwrap();
        assert_eq!(stats::fmt_pct(pct), md_pct);
        assert_eq!(stats::fmt_pct_interval((lo, hi)), md_ci);
        assert_eq!(col("mean_verdict_vs_opportunistic"), md_verdict);
        let wpct: f64 = col("worst25_change_vs_opportunistic_pct").parse().unwrap();
        assert_eq!(stats::fmt_pct(wpct), cell(row, 9));
        std::fs::remove_dir_all(&dir).unwrap();
        // The sign convention is stated above the tables.
        assert!(md.contains("change in finish time; negative = faster"));
        assert!(terminal.contains("change in finish time; negative = faster"));
    }

    #[test]
    fn sentences_follow_the_verdicts() {
        let (md, stats) = report(None);
        let c = stats[0].comparison(Strategy::Mace, Strategy::Opportunistic).unwrap();
        assert_eq!(c.mean.verdict, Verdict::Faster);
        assert!(md.contains("MACE is faster than Opportunistic on the mean (-6.7%"), "{md}");
        // The worst 25 % of 4 seeds is each strategy's slowest trial: -4.0 %, but 4 pairs
        // are too few for a bootstrap interval, so no verdict.
        assert_eq!(c.worst25.verdict, Verdict::NoClearDifference);
        assert!(
            md.contains("shows no clear difference from it on the worst 25 % of starts (-4.0%, 95 % interval -)"),
            "{md}"
        );
        assert!(md.contains("- MACE against Opportunistic, mean: faster on maze; slower on none"));
        // Rendezvous is slower than MACE on every seed (+30 +10 +35 +20 steps).
        assert!(md.contains("MACE is faster than Rendezvous on the mean"), "{md}");
        assert!(!md.contains("beats"), "no unqualified claims");
        assert!(md.contains("no `windows.csv`"));

        // MACE's seed 3 at 140 instead of 120: differences -10 -5 -10 +15 against
        // Opportunistic, mean -2.5 with an interval across 0; the text must say so.
        let mut recs = records();
        for r in &mut recs {
            if r.row.key.strategy == Strategy::Mace && r.row.key.seed == 3 {
                r.row.steps = 140;
            }
        }
        let (md, stats) = report_of(recs, None, false);
        let c = stats[0].comparison(Strategy::Mace, Strategy::Opportunistic).unwrap();
        assert_eq!(c.mean.verdict, Verdict::NoClearDifference);
        assert!(
            md.contains("MACE shows no clear difference from Opportunistic on the mean (-2.2%"),
            "{md}"
        );
        assert!(md.contains("mean: faster on none; slower on none; no clear difference on maze"));
    }

    #[test]
    fn the_window_table_appears_with_window_data() {
        let rows =
            crate::windows_report::parse_windows(crate::windows_report::tests::FIXTURE).unwrap();
        let w = WindowData { rows, explore: None };
        let (md, _) = report(Some(&w));
        assert!(md.contains("### maze"), "{md}");
        assert!(md.contains("| MACE | windows | 4 | 1.0 |"), "4 windows over 4 trials: {md}");
        assert!(md.contains("| Rendezvous | meetings | 2 |"), "{md}");
        assert!(md.contains("windows_maze.png"));
        // The lookahead budget of the default config: δ × speed.
        let c = mace_sim::SimConfig::default();
        let b = c.windows.lookahead_steps as f64 * c.speed_m_per_step;
        assert!(md.contains(&format!("Lookahead budget `δ × speed`: {b:.0} m.")), "{md}");
        assert!(
            md.contains("- MACE on maze: both robots pursued 25 % of its 4 unforced windows"),
            "{md}"
        );
    }

    #[test]
    fn the_paper_seeds_table_carries_the_papers_figure() {
        let (md, _) = report_of(records(), None, true);
        let row = md
            .lines()
            .filter(|l| l.starts_with("| maze | MACE | Opportunistic |"))
            .nth(1)
            .unwrap_or_else(|| panic!("{md}"));
        assert_eq!(cell(row, 12), "-3.1%", "{row}");
        assert!(md.contains("the paper's figure is inside the interval"), "{md}");
    }
}
