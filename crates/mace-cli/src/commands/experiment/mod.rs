//! `mace experiment`: the reported protocol end to end — the four shipped maps, every
//! strategy, seeds 0–99 ([`DEFAULT_SEEDS`]), CSVs only — then the connectivity analysis of
//! each map and `docs/results.md` with its figures, all from that one run. The paper's
//! 20-seed figures are kept as a secondary table computed from seeds 0–19 of the same run.
//! Tuning uses the disjoint seeds 100–119 ([`TUNING_SEEDS`]), never these.
//!
//! The run itself is a `mace run` (same directory layout, resumable); the report is built
//! only from the run directory's CSVs (`summary.csv`, `progress.csv`, `windows.csv`) and
//! the shipped maps, so `--report-only` rebuilds it without running a trial. The text is
//! made in [`results_md`], whose comparative sentences follow the paired verdicts.

mod results_md;

use crate::commands::run::csv_out::TrialRecord;
use crate::commands::run::manifest::{LogDetail, Manifest};
use crate::commands::run::report::{self, PlotInputs};
use crate::commands::run::{self, resume};
use crate::error::{BadInputExt, bad_input};
use crate::plots::{self, CfbEdge, CfbMapInput, CfbScatterInput, CfbScatterPoint};
use crate::{configload, mapload};
use anyhow::Context;
use mace_core::analysis::{MapAnalysis, TOP_FRACTION};
use mace_sim::Strategy;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The maps of the paper's Fig. 2, in report order.
pub const MAPS: [&str; 4] = ["maze", "tunnels", "tunnels_modified", "urban"];

/// Seeds per map and strategy of the reported protocol (seeds 0–99).
pub const DEFAULT_SEEDS: u64 = 100;

/// The seeds the shipped configs were tuned on (`docs/tuning.md`), disjoint from the
/// reported ones.
pub const TUNING_SEEDS: std::ops::Range<u64> = 100..120;

/// The paper's seed count; its figures are compared with seeds 0–19 of the same run.
pub const PAPER_SEEDS: u64 = 20;

/// The strategies `--ablation` adds, in report order: each MACE variant alone, their chosen
/// combination, then value-weighed pursuit, which came after the combination was chosen
/// (`docs/strategies.md`).
pub const ABLATION: [&str; 6] =
    ["mace-anchor", "mace-partner", "mace-frontier", "mace-cap", "mace-adaptive", "mace-value"];

/// The ablation's run directory inside `--out`.
pub const ABLATION_DIR: &str = "ablation";

/// [`ABLATION`] as strategies.
pub fn ablation_strategies() -> Vec<Strategy> {
    ABLATION.iter().map(|n| Strategy::by_name(n).expect("a built-in strategy")).collect()
}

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
    /// Seeds per map and strategy (seeds 0–99 by default; the configs were tuned on the
    /// disjoint seeds 100–119).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SEEDS,
          value_parser = super::whole_number, allow_negative_numbers = true)]
    pub seeds: u64,
    /// First seed.
    #[arg(long, value_name = "S", default_value_t = 0,
          value_parser = super::whole_number, allow_negative_numbers = true)]
    pub seed_base: u64,
    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N", value_parser = super::whole_usize, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Finish an interrupted experiment in --out.
    #[arg(long)]
    pub resume: bool,
    /// Only rebuild the report from a finished --out directory (with its ablation, when
    /// --out holds one).
    #[arg(long)]
    pub report_only: bool,
    /// Also run the MACE variants (mace-anchor, mace-partner, mace-frontier, mace-cap,
    /// mace-adaptive, mace-value) on the same maps and seeds into --out/ablation, and add an "Ablation"
    /// section to results.md comparing each with MACE, Opportunistic and Rendezvous.
    #[arg(long)]
    pub ablation: bool,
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
            cell_size: None,
            exact: false,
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
    let ablation_dir = args.out.join(ABLATION_DIR);
    if args.ablation && !args.report_only {
        // A fresh ablation takes the main run's seeds; an interrupted one resumes.
        let resume = ablation_dir.join(run::manifest::MANIFEST_FILE).exists() && args.resume;
        let run_args = run::Args {
            map: if resume { Vec::new() } else { MAPS.iter().map(|m| m.to_string()).collect() },
            seeds: (!resume).then_some(manifest.seeds),
            strategy: (!resume).then(|| ABLATION.join(",")),
            config: None,
            set: Vec::new(),
            cell_size: None,
            exact: false,
            out: Some(ablation_dir.clone()),
            threads: args.threads,
            seed_base: (!resume).then_some(manifest.seed_base),
            log: (!resume).then_some(LogDetail::None),
            shard: None,
            resume,
        };
        run::run(&run_args, out)?;
    }
    let names: Vec<String> = manifest.maps.iter().map(|m| m.name.clone()).collect();
    if names != MAPS || manifest.strategies != run::DEFAULT_STRATEGIES || manifest.shard.is_some() {
        return Err(bad_input(format!(
            "{}: not an experiment directory (it must hold {} on {}, unsharded)",
            args.out.display(),
            run::DEFAULT_STRATEGIES.map(|s| s.name()).join(", "),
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
    // The paper's 20 seeds, from the same run, when it has more.
    let paper_seeds: Vec<&TrialRecord> = records
        .iter()
        .copied()
        .filter(|r| r.row.key.seed < manifest.seed_base + PAPER_SEEDS)
        .collect();
    let stats20 = (manifest.seeds > PAPER_SEEDS)
        .then(|| report::finish_stats(&names, &manifest.strategies, &paper_seeds));
    let windows = report::read_window_data(&args.out)?;
    let ablation = if ablation_dir.join(run::manifest::MANIFEST_FILE).exists() {
        Some(read_ablation(&ablation_dir, &manifest, &records)?)
    } else if args.ablation {
        return Err(bad_input(format!(
            "{}: no ablation run; run it with `mace experiment --ablation --resume --out {}`",
            ablation_dir.display(),
            args.out.display()
        )));
    } else {
        None
    };

    let fig_dir = args.docs.join(FIGURES_DIR);
    std::fs::create_dir_all(&fig_dir)
        .bad_input(|| format!("{}: cannot create", fig_dir.display()))?;
    // Figs. 3 and 4 and the window figures are drawn afresh from the run's CSVs, so the
    // report's figures follow the plotting code even for an older run directory.
    let inputs = PlotInputs {
        manifest: Some(&manifest),
        strategies: &manifest.strategies,
        windows: windows.as_ref(),
    };
    let files = report::write_plots_into(&fig_dir, &stats, &records, &inputs)?;
    remove_svgs(&files);
    let analyses = analyse_maps(&manifest, &fig_dir)?;
    let text = results_md::results_markdown(&results_md::ReportInputs {
        manifest: &manifest,
        stats: &stats,
        stats20: stats20.as_deref(),
        records: &records,
        conn: &analyses,
        windows: windows.as_ref(),
        ablation: ablation.as_ref(),
    });
    let path = args.docs.join("results.md");
    std::fs::write(&path, text).bad_input(|| format!("{}: cannot write", path.display()))?;
    writeln!(out, "wrote {} and its figures in {}", path.display(), fig_dir.display())?;
    Ok(ExitCode::SUCCESS)
}

/// A finished ablation run, checked against the main run: the same maps and seeds, the
/// [`ABLATION`] strategies. Its statistics are computed over both runs' trials, so every
/// variant is paired with the paper's three on the same seeds.
fn read_ablation(
    dir: &Path,
    main: &Manifest,
    main_records: &[&TrialRecord],
) -> anyhow::Result<results_md::Ablation> {
    let manifest = Manifest::read(dir)?;
    let names: Vec<&str> = manifest.maps.iter().map(|m| m.name.as_str()).collect();
    if names != MAPS
        || manifest.strategies != ablation_strategies()
        || manifest.shard.is_some()
        || (manifest.seed_base, manifest.seeds) != (main.seed_base, main.seeds)
    {
        return Err(bad_input(format!(
            "{}: not this experiment's ablation (it must hold {} on {}, seeds {}..{}, unsharded)",
            dir.display(),
            ABLATION.join(", "),
            MAPS.join(", "),
            main.seed_base,
            main.seed_base + main.seeds
        )));
    }
    let keys = manifest.trial_keys(true);
    let done = resume::read_done(&keys, dir)?;
    if done.len() != keys.len() {
        return Err(bad_input(format!(
            "{}: {} of {} trials done; finish it with `mace experiment --ablation --resume --out {}`",
            dir.display(),
            done.len(),
            keys.len(),
            dir.parent().unwrap_or(dir).display()
        )));
    }
    let mut records: Vec<TrialRecord> = main_records.iter().map(|r| (*r).clone()).collect();
    records.extend(keys.iter().filter_map(|k| done.get(k)).cloned());
    let mut strategies = main.strategies.clone();
    strategies.extend(manifest.strategies.iter().copied());
    let refs: Vec<&TrialRecord> = records.iter().collect();
    let maps: Vec<String> = MAPS.iter().map(|m| m.to_string()).collect();
    let stats = report::finish_stats(&maps, &strategies, &refs);
    let windows = report::read_window_data(dir)?;
    Ok(results_md::Ablation { strategies, stats, records, windows })
}

/// The connectivity metrics of one map.
#[derive(Debug, Clone)]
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
    // Each map on its own colour scale, shown by its colour bar: on a scale shared across
    // maps the map with the lowest values (urban) is one colour.
    for (name, edges, truth) in &tops {
        let input = CfbMapInput {
            map: name.clone(),
            truth,
            edges: edges.iter().map(|&(a, b, v)| CfbEdge::between_cells(a, b, v)).collect(),
            value_range: None,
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
    let files = plots::write_plot(fig_dir, plots::CFB_SCATTER_STEM, &scatter)?;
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
