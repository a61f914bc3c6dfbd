//! The Markdown of a tune: `DIR/tuning.md` (a short header, the chosen values, every
//! configuration tried per map in the style of docs/tuning.md) and, with `--docs DIR`, the
//! same tables under the explanation of what is tuned, why, the selection rule and the
//! stages, so docs/tuning.md can be what `mace tune` writes for the shipped maps.

use super::files::{Marks, TuneManifest};
use super::select::Row;
use crate::stats::{fmt_pct, fmt_steps};
use mace_sim::Strategy;

/// What the tune concluded for one map and strategy.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The map.
    pub map: String,
    /// The strategy.
    pub strategy: Strategy,
    /// The chosen row, if one was chosen.
    pub chosen: Option<Row>,
    /// Why nothing was chosen, when nothing was.
    pub note: Option<String>,
    /// The overlay file written for it (a name inside the tuning directory).
    pub file: Option<String>,
}

/// `100–119`, or `100` for one seed.
pub fn seed_range(base: u64, n: u64) -> String {
    if n <= 1 { base.to_string() } else { format!("{base}–{}", base + n - 1) }
}

/// Which page to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Page {
    /// `DIR/tuning.md`: a short header.
    Report,
    /// `--docs DIR`: the explanation sections first, links relative to docs/.
    Docs,
}

/// The Markdown page. `rows` are in table order (map, strategy, stage, configuration).
pub fn markdown(
    m: &TuneManifest,
    rows: &[(Row, Marks)],
    outcomes: &[Outcome],
    page: Page,
) -> String {
    let mut s = String::new();
    let names: Vec<&str> = m.maps.iter().map(|t| t.map.name.as_str()).collect();
    let strategies: Vec<&str> = m.strategies.iter().map(|s| s.name()).collect();
    let all = seed_range(m.seed_base, m.seeds);
    let screen = if m.stages == 2 { seed_range(m.seed_base, m.screen_seeds) } else { all.clone() };
    match page {
        Page::Report => {
            s.push_str(&format!("# Tuning {} with `mace tune`\n\n", names.join(", ")));
            s.push_str(&format!("Made by `{}`.\n\n", m.command));
            s.push_str(&format!(
                "Tuned: `windows.interval_steps` (`Δc`), `windows.lookahead_steps` (`δ`) and \
                 `windows.missed_limit` of {}, on tuning seeds {all}{}. {}\n\n",
                strategies.join(", "),
                if m.stages == 2 { format!(" (stage 1: {screen})") } else { String::new() },
                rule_text(),
            ));
        }
        Page::Docs => s.push_str(&docs_preamble(m, &all, &screen)),
    }
    s.push_str("## Chosen values\n\n");
    s.push_str(&chosen_table(m, outcomes));
    s.push('\n');
    s.push_str("## Every configuration tried\n\n");
    let team: Vec<String> = m.maps.iter().map(|t| t.map.config.team_size.to_string()).collect();
    let mut team = team;
    team.dedup();
    s.push_str(&format!(
        "\"active\": at least {} windows attended per trial (one per robot). \"vs \
         Opportunistic\": change in mean finish step against Opportunistic on the same seeds \
         (negative = faster).{}\n\n",
        team.join(" / "),
        if m.stages == 2 {
            " *(stage 2 centre)* marks the stage-1 choice stage 2 is built around."
        } else {
            ""
        }
    ));
    for t in &m.maps {
        s.push_str(&format!("### {}\n\n", t.map.name));
        s.push_str(&format!(
            "`Δc0` = {} steps ({}); config: {}.\n\n",
            t.base_interval_steps, t.base_interval_source, t.map.config_source
        ));
        for &strategy in &m.strategies {
            if m.strategies.len() > 1 {
                s.push_str(&format!("#### {} (`{}`)\n\n", strategy.label(), strategy.name()));
            }
            let mine: Vec<&(Row, Marks)> = rows
                .iter()
                .filter(|(r, _)| r.map == t.map.name && r.strategy == strategy)
                .collect();
            s.push_str(&config_table(strategy, &mine, m.reference));
            if let Some(o) = outcomes.iter().find(|o| o.map == t.map.name && o.strategy == strategy)
                && let Some(note) = &o.note
            {
                s.push_str(&format!("\n**Nothing chosen**: {note}\n"));
            }
            s.push('\n');
        }
    }
    s
}

/// The rule in one paragraph.
fn rule_text() -> &'static str {
    "**Selection rule**: the configuration with the lowest mean finish step of the tuned \
     strategy among the *active* ones of the last stage — on average at least one window \
     attended per robot per trial; ties go to the smaller `Δc`, then the smaller `δ`, then \
     the smaller `missed_limit`. When no configuration is active nothing is chosen."
}

fn chosen_table(m: &TuneManifest, outcomes: &[Outcome]) -> String {
    let (vs_head, vs_rule) = if m.reference { (" vs Opportunistic |", "---|") } else { ("", "") };
    let mut s = format!(
        "| map | strategy | `Δc` (steps) | `δ` (steps) | `missed_limit` | mean finish |{vs_head} \
         seeds | overlay |\n|---|---|---|---|---|---|{vs_rule}---|---|\n",
    );
    for o in outcomes {
        match &o.chosen {
            Some(r) => {
                let vs = if m.reference {
                    format!(" {} |", r.vs_opportunistic_pct().map_or("-".to_string(), fmt_pct))
                } else {
                    String::new()
                };
                s.push_str(&format!(
                    "| {} | {} | {} | {} | {} | {} |{vs} {} | `{}` |\n",
                    o.map,
                    o.strategy.name(),
                    r.point.interval_steps,
                    r.point.lookahead_steps,
                    r.point.missed_limit,
                    fmt_steps(r.mean_finish()),
                    seed_range(r.seed_base, r.seeds),
                    o.file.as_deref().unwrap_or("-"),
                ));
            }
            None => s.push_str(&format!(
                "| {} | {} | — | — | — | no active configuration |{} {} | — |\n",
                o.map,
                o.strategy.name(),
                if m.reference { " |" } else { "" },
                seed_range(m.seed_base, m.seeds)
            )),
        }
    }
    s
}

fn config_table(strategy: Strategy, rows: &[&(Row, Marks)], reference: bool) -> String {
    let vs_head = if reference { " vs Opportunistic |" } else { "" };
    let vs_rule = if reference { "---|" } else { "" };
    let mut s = format!(
        "| stage | seeds | Δc | δ | missed_limit | {} mean finish |{vs_head} windows attended \
         / trial | successful / scheduled | forced / trial | active |\n\
         |---|---|---|---|---|---|{vs_rule}---|---|---|---|\n",
        strategy.label()
    );
    for (r, marks) in rows {
        let mut mean = fmt_steps(r.mean_finish());
        if marks.chosen {
            mean.push_str(" **(chosen)**");
        } else if marks.stage2_centre {
            mean.push_str(" *(stage 2 centre)*");
        }
        let vs = if reference {
            format!(" {} |", r.vs_opportunistic_pct().map_or("-".to_string(), fmt_pct))
        } else {
            String::new()
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {mean} |{vs} {:.1} | {:.1} / {:.1} | {:.1} | {} |\n",
            r.stage,
            seed_range(r.seed_base, r.seeds),
            r.point.interval_steps,
            r.point.lookahead_steps,
            r.point.missed_limit,
            r.attended_per_trial(),
            r.successful_per_trial(),
            r.scheduled_per_trial(),
            r.forced_per_trial(),
            if r.active() { "yes" } else { "no" },
        ));
    }
    s
}

/// The explanation sections of docs/tuning.md, describing what `mace tune` did.
fn docs_preamble(m: &TuneManifest, all: &str, screen: &str) -> String {
    let maps = m.maps.iter().map(|t| t.map.spec.as_str()).collect::<Vec<_>>().join(",");
    let seeds_note = if m.seed_base >= super::REPORTED_SEEDS_END {
        format!(
            "every choice below was made on **other seeds**, {all}. Nothing was tuned on seeds \
             0–99."
        )
    } else {
        format!(
            "the choices below were made on seeds {all}, which **overlap** them \
             (`--allow-reported-seeds`): do not report results on those seeds with these values."
        )
    };
    let stages = if m.stages == 2 {
        format!(
            "**Stages.** Stage 1 screens `Δc` ∈ {{1, 2, 3}} × `Δc0`, `δ` ∈ {{0.15, 0.3}} × `Δc`, \
             `missed_limit` ∈ {{2, 4}} on seeds {screen}. Stage 2 refines around stage 1's \
             choice (a multiple `m` of `Δc0`, a fraction `f`, a limit `l`) on seeds {all}: \
             `Δc` ∈ {{m − 1, m, m + 1}} × `Δc0` (none below `Δc0`), `δ` ∈ {{f − 0.05, f}} × \
             `Δc` (the lower fraction at least 0.05), `missed_limit` ∈ {{l, l + 2}}. `δ` is \
             rounded to whole steps half to even (150 × 0.15 = 22.5 → 22, 450 × 0.15 = 67.5 → \
             68). The choice is made on stage 2's rows; when stage 1 has no active \
             configuration there is no stage 2 and nothing is chosen.\n\n"
        )
    } else {
        format!("**Stages.** One stage, on seeds {all}, over the grid the command line gave.\n\n")
    };
    format!(
        "# Tuning the window parameters\n\n\
         This page is written by `mace tune` (`{}`); the run directory holds the same tables \
         as `tuning.csv` and every trial in `trials.csv`. The reported experiment \
         ([`results.md`](results.md)) runs seeds 0–99; {seeds_note}\n\n\
         ## What was tuned and why\n\n\
         The paper adjusts `Δc` and `δ` per map \"to reflect the relative time required to \
         traverse each environment\" (Sec. V-A). A map's config starts from \
         `SimConfig::scaled_for(map size)` (every length and time scaled by the map's \
         diagonal against the 250 m maze; see [`config.md`](config.md)); the grid is relative \
         to the untuned `Δc` of 150 steps scaled the same way, called `Δc0` below (the maze's \
         150 steps; the window defaults of a map without a config are the fit to what this \
         protocol chose on the shipped maps). Only three window \
         parameters are tuned per map:\n\n\
         - `windows.interval_steps` (`Δc`) — also the Rendezvous meeting interval (the paper \
         uses one `Δc` for both), so Rendezvous runs with the same value;\n\
         - `windows.lookahead_steps` (`δ`);\n\
         - `windows.missed_limit` (misses before a mandatory rendezvous).\n\n\
         Exploration weights, radii, sensing and communication keep the map's config, \
         identical for all strategies. A MACE variant's own parameters (`variants.*`) keep \
         their config values.\n\n\
         **Selection rule.** Pick the configuration with the lowest mean finish step of the \
         tuned strategy, among those in which it is *active*: on average at least one window \
         attended per robot per trial (`windows_attended ≥ 3` for three robots). Without that \
         condition the lowest means on the tunnel maps came from configurations in which MACE \
         never goes to a corridor at all (0 windows attended, exactly Opportunistic's \
         trajectories); choosing those would report Opportunistic under MACE's name. Ties go \
         to the smaller `Δc`, then the smaller `δ`, then the smaller `missed_limit`; with no \
         active configuration nothing is chosen and the table says so.\n\n\
         {stages}\
         Each configuration is the trials of\n\n\
         ```sh\n\
         mace run --map MAP --seeds N --seed-base {} --strategy STRATEGY --log none \\\n  \
         --set windows.interval_steps=Δc --set windows.lookahead_steps=δ --set \
         windows.missed_limit=L\n\
         ```\n\n\
         with the map's own config; Opportunistic runs once on the same seeds as the \
         reference. To tune them again: `mace tune --map {maps} --out DIR --docs docs`.\n\n",
        m.command, m.seed_base,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_ranges() {
        assert_eq!(seed_range(100, 20), "100–119");
        assert_eq!(seed_range(100, 1), "100");
    }
}
