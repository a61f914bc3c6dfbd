//! `mace experiment`: the paper's protocol end to end — the four shipped maps, every
//! strategy, 20 seeded starts, CSVs only — then the connectivity analysis of each map and
//! `docs/results.md` with its figures, all from that one run.
//!
//! The run itself is a `mace run` (same directory layout, resumable); the report is built
//! only from the run directory's CSVs and the shipped maps, so `--report-only` rebuilds it
//! without running a trial.

use crate::commands::run::csv_out::TrialRecord;
use crate::commands::run::manifest::{LogDetail, Manifest};
use crate::commands::run::report::{self, MapStats, label};
use crate::commands::run::{self, resume};
use crate::error::{BadInputExt, bad_input};
use crate::plots::{
    self, COVERAGE_STEM, CfbEdge, CfbMapInput, CfbScatterInput, CfbScatterPoint, FINISH_STEM,
};
use crate::stats::CoverageBand;
use crate::{configload, mapload};
use anyhow::Context;
use mace_core::analysis::{MapAnalysis, TOP_FRACTION};
use mace_sim::Strategy;
use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The maps of the paper's Fig. 2, in report order.
pub const MAPS: [&str; 4] = ["maze", "tunnels", "tunnels_modified", "urban"];

/// The paper's mean improvement of MACE over Opportunistic per map, percent (SPEC §10).
pub const PAPER_IMPROVEMENT_VS_OPPORTUNISTIC: [(&str, f64); 4] =
    [("maze", 3.1), ("tunnels", 1.9), ("tunnels_modified", 10.3), ("urban", 8.9)];

/// Where the figures go inside `--docs`.
const FIGURES_DIR: &str = "results";

/// Arguments of `mace experiment`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run directory (a `mace run` directory; resumable with --resume).
    #[arg(long, default_value = "runs/experiment", value_name = "DIR")]
    pub out: PathBuf,
    /// Where `results.md` and its figures (`results/`) are written.
    #[arg(long, default_value = "docs", value_name = "DIR")]
    pub docs: PathBuf,
    /// Seeds per map and strategy.
    #[arg(long, default_value_t = 20)]
    pub seeds: u64,
    /// First seed.
    #[arg(long, default_value_t = 0)]
    pub seed_base: u64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Finish an interrupted experiment in --out.
    #[arg(long)]
    pub resume: bool,
    /// Only rebuild the report from a finished --out directory.
    #[arg(long)]
    pub report_only: bool,
}

/// Runs the experiment and writes the report.
///
/// # Errors
/// Bad input for an occupied or incomplete `--out`; internal failure when a file cannot be
/// written.
pub fn run(args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    if !args.report_only {
        let run_args = run::Args {
            map: if args.resume {
                Vec::new()
            } else {
                MAPS.iter().map(|m| m.to_string()).collect()
            },
            seeds: (!args.resume).then_some(args.seeds),
            strategy: None,
            config: None,
            set: Vec::new(),
            out: Some(args.out.clone()),
            threads: args.threads,
            seed_base: (!args.resume).then_some(args.seed_base),
            log: (!args.resume).then_some(LogDetail::None),
            shard: None,
            resume: args.resume,
        };
        run::run(&run_args, out)?;
    }
    let manifest = Manifest::read(&args.out)?;
    let names: Vec<String> = manifest.maps.iter().map(|m| m.name.clone()).collect();
    if names != MAPS || manifest.strategies != Strategy::ALL || manifest.shard.is_some() {
        return Err(bad_input(format!(
            "{}: not an experiment directory (it must hold every strategy on {}, unsharded)",
            args.out.display(),
            MAPS.join(", ")
        )));
    }
    let keys = manifest.trial_keys(true);
    let done = resume::read_done(&keys, &args.out)?;
    if done.len() != keys.len() {
        return Err(bad_input(format!(
            "{}: {} of {} trials done; finish it with `mace experiment --resume --out {}`",
            args.out.display(),
            done.len(),
            keys.len(),
            args.out.display()
        )));
    }
    let records: Vec<&TrialRecord> = keys.iter().filter_map(|k| done.get(k)).collect();
    let stats = report::finish_stats(&names, &manifest.strategies, &records);

    let fig_dir = args.docs.join(FIGURES_DIR);
    std::fs::create_dir_all(&fig_dir)
        .bad_input(|| format!("{}: cannot create", fig_dir.display()))?;
    // Figs. 3 and 4 come from the run directory; the report keeps their PNGs.
    for map in &names {
        for stem in [FINISH_STEM, COVERAGE_STEM] {
            let name = format!("{stem}_{map}.png");
            let from = args.out.join(report::PLOTS_DIR).join(&name);
            std::fs::copy(&from, fig_dir.join(&name)).with_context(|| {
                format!("copying {} into {}", from.display(), fig_dir.display())
            })?;
        }
    }
    let analyses = analyse_maps(&manifest, &fig_dir)?;
    let text = results_markdown(&manifest, &stats, &records, &analyses);
    let path = args.docs.join("results.md");
    std::fs::write(&path, text).bad_input(|| format!("{}: cannot write", path.display()))?;
    writeln!(out, "wrote {} and its figures in {}", path.display(), fig_dir.display())?;
    Ok(ExitCode::SUCCESS)
}

/// The connectivity metrics of one map.
struct Connectivity {
    map: String,
    vertices: usize,
    move_edges: usize,
    comm_edges: usize,
    cfb_top_mean: f64,
    p_encounter: f64,
    free_cells: usize,
}

/// Analyses every map of the run with its own config (spacing, comm model) and draws
/// Fig. 5 per map and Fig. 6.
fn analyse_maps(manifest: &Manifest, fig_dir: &Path) -> anyhow::Result<Vec<Connectivity>> {
    let mut found = Vec::new();
    let mut tops = Vec::new();
    for entry in &manifest.maps {
        let map = mapload::load(&entry.name)?;
        let cfg = configload::resolve(&map, None)?.config;
        let res = map.truth.geometry().resolution_m();
        let spacing = ((cfg.windows.graph_spacing_m / res).round() as u32).max(1);
        let a = MapAnalysis::compute(&map.truth, spacing, &cfg.comm)
            .with_context(|| format!("analysing map `{}`", entry.name))?;
        tops.push((entry.name.clone(), a.top_edges(TOP_FRACTION), map.truth.clone()));
        found.push(Connectivity {
            map: entry.name.clone(),
            vertices: a.graph.vertex_count(),
            move_edges: a.move_edges.len(),
            comm_edges: a.comm_edges.len(),
            cfb_top_mean: a.cfb_top_mean,
            p_encounter: a.p_encounter,
            free_cells: map.truth.free_count(),
        });
    }
    // One colour scale for every map, so the panels compare like the paper's.
    let (lo, hi) = tops
        .iter()
        .flat_map(|(_, e, _)| e.iter().map(|x| x.2))
        .fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    for (name, edges, truth) in &tops {
        let input = CfbMapInput {
            map: name.clone(),
            truth,
            edges: edges.iter().map(|&(a, b, v)| CfbEdge::between_cells(a, b, v)).collect(),
            value_range: lo.is_finite().then_some((lo, hi)),
        };
        let files =
            plots::write_cfb_map_plot(fig_dir, &format!("{}_{name}", plots::CFB_MAP_STEM), &input)?;
        remove_svgs(&files);
    }
    let scatter = CfbScatterInput {
        title: "Maps by suitability for opportunistic exploration".into(),
        points: found
            .iter()
            .map(|c| CfbScatterPoint {
                label: c.map.clone(),
                p_encounter: c.p_encounter,
                cfb_top5_mean: c.cfb_top_mean,
            })
            .collect(),
    };
    let files = plots::write_cfb_scatter_plot(fig_dir, plots::CFB_SCATTER_STEM, &scatter)?;
    remove_svgs(&files);
    Ok(found)
}

/// The report keeps PNGs only (the SVGs of Fig. 5 embed the map and are large); the run
/// directory and `mace analyze` remain the way to vector figures.
fn remove_svgs(files: &[PathBuf]) {
    for f in files.iter().filter(|f| f.extension().is_some_and(|e| e == "svg")) {
        let _ = std::fs::remove_file(f);
    }
}

/// MACE's improvement over the baselines on one map, percent (positive: MACE is faster).
struct Improvement {
    map: String,
    vs_opportunistic: f64,
    vs_opportunistic_worst: f64,
    vs_rendezvous: f64,
    vs_rendezvous_worst: f64,
    paper: Option<f64>,
}

/// Per map and strategy: means over trials of the effort counters.
#[derive(Debug, Clone, Copy, Default)]
struct Effort {
    trials: f64,
    steps: f64,
    robot_steps: f64,
    travel: f64,
    wait: f64,
    redundant: f64,
    link_ups: f64,
    attended: f64,
    scheduled: f64,
    successful: f64,
    missed: f64,
    forced: f64,
    meetings: f64,
}

fn effort(records: &[&TrialRecord], map: &str, s: Strategy) -> Effort {
    let mut e = Effort::default();
    for r in records.iter().filter(|r| r.row.key.map == map && r.row.key.strategy == s) {
        let c = &r.row.comm;
        e.trials += 1.0;
        e.steps += r.row.steps as f64;
        e.robot_steps += (r.row.steps as f64) * r.row.distance_m.len() as f64;
        e.travel += c.comm_travel_steps as f64;
        e.wait += c.wait_steps as f64;
        e.redundant += c.redundant_cells as f64;
        e.link_ups += f64::from(c.link_ups);
        e.attended += f64::from(c.windows_attended);
        e.scheduled += f64::from(c.windows_scheduled);
        e.successful += f64::from(c.windows_successful);
        e.missed += f64::from(c.windows_missed);
        e.forced += f64::from(c.forced_rendezvous);
        e.meetings += f64::from(c.meetings);
    }
    let n = e.trials.max(1.0);
    Effort {
        trials: e.trials,
        steps: e.steps / n,
        robot_steps: e.robot_steps / n,
        travel: e.travel / n,
        wait: e.wait / n,
        redundant: e.redundant / n,
        link_ups: e.link_ups / n,
        attended: e.attended / n,
        scheduled: e.scheduled / n,
        successful: e.successful / n,
        missed: e.missed / n,
        forced: e.forced / n,
        meetings: e.meetings / n,
    }
}

/// Improvement of `value` over `baseline` in percent (positive: `value` is faster).
fn improvement(value: f64, baseline: f64) -> f64 {
    100.0 * (baseline - value) / baseline
}

fn coverage_bands(records: &[&TrialRecord], map: &str) -> Vec<(Strategy, CoverageBand)> {
    Strategy::ALL
        .iter()
        .map(|&s| {
            let trials: Vec<Vec<(u64, f64, f64)>> = records
                .iter()
                .filter(|r| r.row.key.map == map && r.row.key.strategy == s)
                .map(|r| {
                    r.progress
                        .iter()
                        .map(|p| (p.step, f64::from(p.global), f64::from(p.shared)))
                        .collect()
                })
                .collect();
            (s, CoverageBand::from_trials(&trials))
        })
        .collect()
}

/// Fraction of the common steps (up to the shortest curve) at which `who`'s mean of `pick`
/// is above both others.
fn lead_fraction(
    bands: &[(Strategy, CoverageBand)],
    who: Strategy,
    pick: impl Fn(&CoverageBand, usize) -> f64,
) -> f64 {
    let Some((_, mine)) = bands.iter().find(|(s, _)| *s == who) else { return 0.0 };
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

fn results_markdown(
    manifest: &Manifest,
    stats: &[MapStats],
    records: &[&TrialRecord],
    conn: &[Connectivity],
) -> String {
    let mut md = String::new();
    let seeds = format!("{}–{}", manifest.seed_base, manifest.seed_base + manifest.seeds - 1);
    let _ = writeln!(md, "# Results: the paper's experiment\n");
    let _ = writeln!(
        md,
        "Generated by `mace experiment` from its own run — edit the generator \
         (`crates/mace-cli/src/commands/experiment.rs`), not this file. Regenerate everything, \
         trials included, with\n\n```sh\ncargo run --release -- experiment --out runs/experiment --docs docs\n```\n"
    );
    let _ = writeln!(
        md,
        "**Protocol** (paper Sec. V-A): the four shipped maps, {} robots, {} m LiDAR, line-of-sight \
         communication ({}), seeds {seeds} ({} per map and strategy, each seed the same start for every \
         strategy), stop at {:.0} % shared coverage, every strategy. Parameters per map are \
         [`configs/<map>.yaml`](../configs/), shared by all strategies; they were tuned on seeds 100–119 \
         only (see *Tuning* below). Every one of the {} trials {}.\n",
        manifest.maps[0].config.team_size,
        manifest.maps[0].config.lidar_range_m,
        serde_json::to_string(&manifest.maps[0].config.comm).unwrap_or_default(),
        manifest.seeds,
        manifest.maps[0].config.coverage_target * 100.0,
        records.len(),
        if records.iter().all(|r| r.row.finished) {
            "finished"
        } else {
            "did **not** finish — see the table"
        },
    );
    let trial_s: f64 = records.iter().map(|r| r.row.wall_s).sum();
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
    for m in stats {
        for (s, f) in &m.strategies {
            let _ = writeln!(
                md,
                "| {} | {} | {}/{} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} |",
                m.map,
                label(*s),
                f.n_finished,
                f.n,
                f.mean,
                f.min,
                f.max,
                f.std,
                f.worst25_mean
            );
        }
    }
    let _ = writeln!(
        md,
        "\nMACE's improvement (positive: MACE finishes sooner), against the paper's figure where it gives one:\n"
    );
    let _ = writeln!(
        md,
        "| map | vs Opportunistic, mean | vs Opportunistic, worst 25 % | vs Rendezvous, mean | vs Rendezvous, worst 25 % | paper, vs Opportunistic, mean |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for m in stats {
        let get = |s: Strategy| m.strategies.iter().find(|(x, _)| *x == s).map(|(_, f)| *f);
        let (Some(mc), Some(op), Some(rv)) =
            (get(Strategy::Mace), get(Strategy::Opportunistic), get(Strategy::Rendezvous))
        else {
            continue;
        };
        let paper =
            PAPER_IMPROVEMENT_VS_OPPORTUNISTIC.iter().find(|(n, _)| *n == m.map).map(|(_, v)| *v);
        let row = Improvement {
            map: m.map.clone(),
            vs_opportunistic: improvement(mc.mean, op.mean),
            vs_opportunistic_worst: improvement(mc.worst25_mean, op.worst25_mean),
            vs_rendezvous: improvement(mc.mean, rv.mean),
            vs_rendezvous_worst: improvement(mc.worst25_mean, rv.worst25_mean),
            paper,
        };
        let _ = writeln!(
            md,
            "| {} | {:+.1} % | {:+.1} % | {:+.1} % | {:+.1} % | {} |",
            row.map,
            row.vs_opportunistic,
            row.vs_opportunistic_worst,
            row.vs_rendezvous,
            row.vs_rendezvous_worst,
            paper.map_or("—".to_string(), |p| format!("{p:+.1} %"))
        );
        rows.push(row);
    }
    let _ = writeln!(md);
    for m in &manifest.maps {
        let _ = writeln!(md, "![Finish steps on {0}]({FIGURES_DIR}/{FINISH_STEM}_{0}.png)", m.name);
    }

    // Fig. 4.
    let _ = writeln!(md, "\n## Global and shared coverage over time (Fig. 4)\n");
    let _ =
        writeln!(md, "Mean over trials (a finished trial keeps its final value), ±1 std shaded.\n");
    let _ = writeln!(
        md,
        "| map | steps to 50 % / 90 % shared coverage, MACE | Rendezvous | Opportunistic | Rendezvous leads shared coverage | Rendezvous trails global coverage |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let mut rendezvous_claims = Vec::new();
    for m in &manifest.maps {
        let bands = coverage_bands(records, &m.name);
        let at = |s: Strategy| {
            bands.iter().find(|(x, _)| *x == s).map_or("—".to_string(), |(_, b)| {
                let f = |l: f64| first_step_at(b, l).map_or("—".to_string(), |v| v.to_string());
                format!("{} / {}", f(0.5), f(0.9))
            })
        };
        let lead = lead_fraction(&bands, Strategy::Rendezvous, |b, k| b.shared_mean[k]);
        let trail = lead_fraction(&bands, Strategy::Rendezvous, |b, k| -b.global_mean[k]);
        rendezvous_claims.push((m.name.clone(), lead, trail));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.0} % of the time | {:.0} % of the time |",
            m.name,
            at(Strategy::Mace),
            at(Strategy::Rendezvous),
            at(Strategy::Opportunistic),
            lead * 100.0,
            trail * 100.0
        );
    }
    let _ = writeln!(
        md,
        "\n(\"Leads\" and \"trails\": share of the steps up to the shortest mean curve at which Rendezvous's mean is above, respectively below, both other strategies'.)\n"
    );
    for m in &manifest.maps {
        let _ = writeln!(
            md,
            "![Coverage over time on {0}]({FIGURES_DIR}/{COVERAGE_STEM}_{0}.png)",
            m.name
        );
    }

    // Figs. 5 and 6.
    let _ = writeln!(md, "\n## Map connectivity (Figs. 5 and 6)\n");
    let _ = writeln!(
        md,
        "On the true map's planning graphs (lattice spacing from each map's config): current-flow betweenness \
         of every `G_move` edge (unit conductances, normalised as networkx's \
         `edge_current_flow_betweenness_centrality(normalized=True)`), the mean of the top 5 %, and \
         `P_encounter = |E_comm| / C(|V|, 2)`. `mace analyze --map NAME` prints the same figures.\n"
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

    // Side by side.
    let _ = writeln!(md, "## Side by side with the paper (SPEC §10)\n");
    let _ = writeln!(md, "| the paper reports | here |");
    let _ = writeln!(md, "|---|---|");
    let best = rows
        .iter()
        .flat_map(|r| [r.vs_opportunistic, r.vs_rendezvous])
        .fold(f64::NEG_INFINITY, f64::max);
    let _ = writeln!(
        md,
        "| exploration time reduced by up to 23 % against the baselines | best MACE improvement over a baseline: {best:+.1} % (mean) |"
    );
    for r in &rows {
        if let Some(p) = r.paper {
            let _ = writeln!(
                md,
                "| {}: MACE {p:+.1} % vs Opportunistic (mean) | {:+.1} % |",
                r.map, r.vs_opportunistic
            );
        }
    }
    let widen = rows
        .iter()
        .map(|r| r.vs_opportunistic_worst - r.vs_opportunistic)
        .fold(f64::NEG_INFINITY, f64::max);
    let _ = writeln!(
        md,
        "| on the worst 25 % the gap to Opportunistic widens by up to 13.6 points | largest widening: {widen:+.1} points |"
    );
    let leads = rendezvous_claims.iter().filter(|(_, l, _)| *l > 0.5).count();
    let trails = rendezvous_claims.iter().filter(|(_, _, t)| *t > 0.5).count();
    let _ = writeln!(
        md,
        "| Rendezvous leads in shared knowledge for most of a trial but lags in global knowledge | leads shared coverage most of the time on {leads} of {} maps; trails global coverage most of the time on {trails} |",
        rendezvous_claims.len()
    );
    let lowest_p = conn
        .iter()
        .min_by(|a, b| a.p_encounter.total_cmp(&b.p_encounter))
        .map(|c| c.map.as_str())
        .unwrap_or("—");
    let highest_cfb = conn
        .iter()
        .max_by(|a, b| a.cfb_top_mean.total_cmp(&b.cfb_top_mean))
        .map(|c| c.map.as_str())
        .unwrap_or("—");
    let _ = writeln!(md, "| urban has the lowest P_encounter | lowest: {lowest_p} |");
    let _ = writeln!(
        md,
        "| the original tunnels have the highest top-5 % CFB | highest: {highest_cfb} |\n"
    );

    // Why.
    let _ = writeln!(md, "## Where the time goes\n");
    let _ = writeln!(
        md,
        "Per trial, mean over seeds. *Heading for teammates* counts robot-steps with a MACE detour or \
         corridor target or a Rendezvous return (a MACE detour still explores the frontiers on its route); \
         *waiting* counts robot-steps standing at a corridor or meeting point; *redundant* counts cells a \
         robot sensed although a teammate already knew them, per explorable cell.\n"
    );
    let _ = writeln!(
        md,
        "| map | strategy | robot-steps | heading for teammates | waiting | redundant cells / explorable | link-ups | windows successful / scheduled | forced rendezvous | meetings |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (k, m) in manifest.maps.iter().enumerate() {
        let free = conn.get(k).map_or(1.0, |c| c.free_cells as f64);
        for s in Strategy::ALL {
            let e = effort(records, &m.name, s);
            let _ = writeln!(
                md,
                "| {} | {} | {:.0} | {:.1} % | {:.1} % | {:.2} | {:.0} | {:.0} / {:.0} | {:.1} | {:.1} |",
                m.name,
                label(s),
                e.robot_steps,
                100.0 * e.travel / e.robot_steps.max(1.0),
                100.0 * e.wait / e.robot_steps.max(1.0),
                e.redundant / free,
                e.link_ups,
                e.successful,
                e.scheduled,
                e.forced,
                e.meetings
            );
        }
    }
    let _ = writeln!(md);
    for (k, r) in rows.iter().enumerate() {
        let m = &manifest.maps[k].name;
        let mc = effort(records, m, Strategy::Mace);
        let op = effort(records, m, Strategy::Opportunistic);
        let spent = 100.0 * (mc.travel + mc.wait) / mc.robot_steps.max(1.0);
        let red_cut = improvement(mc.redundant, op.redundant.max(1.0));
        // Each window has two robots that may go for it.
        let attempted = 100.0 * mc.attended / (2.0 * mc.scheduled).max(1.0);
        let succeeded = 100.0 * mc.successful / mc.scheduled.max(1.0);
        let (mean, worst) = (r.vs_opportunistic, r.vs_opportunistic_worst);
        let verdict = if mean.abs() < 2.0 {
            format!(
                "is within {:.1} % of Opportunistic on the mean (a tie at this sample size)",
                mean.abs()
            )
        } else if mean > 0.0 {
            format!("beats Opportunistic by {mean:.1} % on the mean")
        } else {
            format!("loses to Opportunistic by {:.1} % on the mean", -mean)
        };
        let tail = if worst - mean > 2.0 {
            format!(
                " On the worst 25 % of starts it does {:.1} points better than on the mean ({worst:+.1} %): the \
                 windows keep the slowest trials from the long redundant tails Opportunistic suffers.",
                worst - mean
            )
        } else {
            format!(" On the worst 25 % of starts the difference is {worst:+.1} %.")
        };
        let _ = writeln!(
            md,
            "- **{m}**: MACE {verdict}. {succeeded:.0} % of its windows succeed ({:.0} of {:.0} per trial) and its robots \
             went to the corridor for {attempted:.0} % of the windows they had; the windows cost {spent:.0} % of its \
             robot-steps (heading for or waiting on teammates, {:.1} forced rendezvous per trial) and cut redundantly \
             sensed cells by {red_cut:.0} % against Opportunistic.{tail}",
            mc.successful, mc.scheduled, mc.forced,
        );
    }
    let names = |pick: &dyn Fn(&Improvement) -> bool| -> String {
        let v: Vec<&str> = rows.iter().filter(|r| pick(r)).map(|r| r.map.as_str()).collect();
        if v.is_empty() { "none".to_string() } else { v.join(", ") }
    };
    let losses = names(&|r| r.vs_opportunistic <= -2.0);
    let gains = names(&|r| r.vs_opportunistic >= 2.0);
    let ties = names(&|r| r.vs_opportunistic.abs() < 2.0);
    let tails = names(&|r| r.vs_opportunistic_worst - r.vs_opportunistic > 2.0);
    let rendezvous_wins: Vec<&str> = stats
        .iter()
        .filter(|m| {
            let get = |s: Strategy| m.strategies.iter().find(|(x, _)| *x == s).map(|(_, f)| f.mean);
            matches!((get(Strategy::Rendezvous), get(Strategy::Opportunistic)), (Some(r), Some(o)) if r < o)
        })
        .map(|m| m.map.as_str())
        .collect();
    let _ = writeln!(
        md,
        "\n**Reading the numbers.** MACE is slower than Opportunistic on the mean on: {losses}; faster on: {gains}; \
         within 2 % on: {ties}. Its worst 25 % of starts fare at least 2 points better than its mean on: {tails}. \
         A window pays only when both robots of a pair reach the corridor in time. The corridor is fixed at the \
         encounter between where the two are expected to explore; after `Δc` steps of exploring away from each other \
         the robots are seldom within the lookahead budget of it, so most windows pass without an attempt (the \
         attempt and success rates above), and an attempt whose partner does not come costs the detour and the wait. \
         Those costs are paid on every map; what the extra exchanges save is largest where encounters are rarest \
         (lowest `P_encounter`: {lowest_p}) and in the unlucky starts, where Opportunistic robots re-explore each \
         other's ground for longest. Rendezvous, which forces whole-team meetings, is faster than Opportunistic on \
         the mean on: {}. The paper's MACE gains (SPEC §10) are compared map by map in the side-by-side table above.",
        if rendezvous_wins.is_empty() { "none".to_string() } else { rendezvous_wins.join(", ") }
    );
    let _ = writeln!(md, "\n## Tuning\n");
    let _ = writeln!(
        md,
        "The configs in [`configs/`](../configs/) were chosen by runs on seeds 100–119, never on the reported \
         seeds {seeds}: the sweep varied `windows.interval_steps` (Δc), `windows.lookahead_steps` (δ) and \
         `windows.missed_limit`; Δc is shared with Rendezvous (it sets both the MACE window interval and the \
         Rendezvous meeting interval), and everything else (exploration weights, sensing, radii) is the size-scaled \
         default, the same for all strategies. The per-map choices and the sweep are recorded in \
         [`docs/tuning.md`](tuning.md)."
    );
    md
}
