//! `mace analyze --map NAME|PATH`: the connectivity metrics of paper Sec. V-D on the true map
//! — `|V|`, `|E_move|`, `|E_comm|`, the mean current-flow betweenness of the top 5 % of
//! `G_move` edges, `P_encounter` — and optionally the graph itself as JSON.

use crate::error::{BadInputExt, bad_input};
use crate::mapload;
use anyhow::Context;
use mace_core::analysis::{MapAnalysis, TOP_FRACTION};
use mace_sim::SimConfig;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `mace analyze`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A shipped map name (`mace maps`) or a .map, .yaml/.yml or .txt file.
    #[arg(long, value_name = "NAME|PATH")]
    pub map: String,
    /// Config laid over the map's own (see `mace run --help`); its `comm` model and
    /// `windows.graph_spacing_m` are used [default: none; the shipped map's config, or the
    /// defaults scaled to the map's size].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Set one config field after --config, e.g. `--set comm.range_m=100` (repeatable)
    /// [default: none].
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,
    /// Lattice spacing of the graphs in metres [default: the config's
    /// windows.graph_spacing_m, 5 m unless a config changes it].
    #[arg(long, value_name = "M")]
    pub spacing_m: Option<f64>,
    /// Write the graphs as JSON: vertices with coordinates, both edge lists, each move edge's
    /// length and CFB value [default: not written].
    #[arg(long, value_name = "PATH")]
    pub graph_out: Option<PathBuf>,
}

#[derive(Serialize)]
struct GraphJson<'a> {
    map: &'a str,
    resolution_m: f64,
    spacing_m: f64,
    comm: &'a mace_core::comm::CommModel,
    vertices: Vec<VertexJson>,
    move_edges: Vec<MoveEdgeJson>,
    comm_edges: &'a [(u32, u32)],
    cfb_top5_mean: f64,
    p_encounter: f64,
}

#[derive(Serialize)]
struct VertexJson {
    id: u32,
    cell: [i32; 2],
    x_m: f64,
    y_m: f64,
}

#[derive(Serialize)]
struct MoveEdgeJson {
    u: u32,
    v: u32,
    /// The edge's length: the straight segment for a lattice edge, the path through the
    /// passage for a bridge.
    length_m: f64,
    /// Whether bridging added it (its ends are not joined by a straight segment).
    bridge: bool,
    /// `null` for edges outside the largest connected component.
    cfb: Option<f64>,
}

/// Runs the analysis and prints the metrics.
///
/// # Errors
/// Bad input for an unknown map, unreadable files or bad values; internal failure otherwise.
pub fn run(args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    let map = mapload::load(&args.map)?;
    let overrides =
        crate::configload::Overrides { file: args.config.clone(), sets: args.set.clone() };
    let resolved = crate::configload::resolve_with(&map, &overrides)?;
    let cfg = resolved.config;
    let res = map.truth.geometry().resolution_m();
    let spacing_m = args.spacing_m.unwrap_or(cfg.windows.graph_spacing_m);
    if !(spacing_m.is_finite() && spacing_m >= res) {
        return Err(bad_input(format!(
            "--spacing-m {spacing_m}: must be at least the map resolution ({res} m)"
        )));
    }
    let spacing_cells = (spacing_m / res).round() as u32;
    let started = Instant::now();
    let a = MapAnalysis::compute(&map.truth, spacing_cells, &cfg.comm)
        .bad_input(|| format!("map `{}`: cannot analyse", map.name))?;
    let secs = started.elapsed().as_secs_f64();
    writeln!(out, "config              {}", resolved.source)?;
    write_report(out, &map.name, &cfg, spacing_m, &a, secs)?;
    if let Some(path) = &args.graph_out {
        let json = graph_json(&map.name, &map.truth, spacing_m, &cfg, &a);
        let text = serde_json::to_string(&json).context("encoding the graph")?;
        std::fs::write(path, text).bad_input(|| format!("{}: cannot write", path.display()))?;
        writeln!(out, "wrote {}", path.display())?;
    }
    Ok(ExitCode::SUCCESS)
}

fn write_report(
    out: &mut dyn Write,
    name: &str,
    cfg: &SimConfig,
    spacing_m: f64,
    a: &MapAnalysis,
    secs: f64,
) -> anyhow::Result<()> {
    let v = a.graph.vertex_count();
    writeln!(out, "map                 {name}")?;
    writeln!(out, "lattice spacing     {spacing_m} m")?;
    writeln!(out, "comm model          {}", serde_json::to_string(&cfg.comm)?)?;
    writeln!(out, "|V|                 {v}")?;
    writeln!(out, "|E_move|            {}", a.move_edges.len())?;
    writeln!(out, "|E_comm|            {}", a.comm_edges.len())?;
    writeln!(out, "G_move components   {}", connectivity_line(&a.graph.bridging(), spacing_m))?;
    if a.component_vertices != v {
        writeln!(
            out,
            "largest component   {} of {v} vertices (CFB computed on it)",
            a.component_vertices
        )?;
    }
    let cfb_label = format!("top-{:.0}% CFB mean", TOP_FRACTION * 100.0);
    writeln!(out, "{cfb_label:<20}{:.6}", a.cfb_top_mean)?;
    writeln!(out, "P_encounter         {:.6}", a.p_encounter)?;
    writeln!(out, "time                {secs:.2} s")?;
    Ok(())
}

/// The components of `G_move` (one per free-space component) and what the lattice alone
/// had, e.g. `1 (one per free area; the 5 m lattice alone: 45 pieces, joined by 66 bridge
/// edges)`.
pub fn connectivity_line(b: &mace_core::planning_graph::Bridging, spacing_m: f64) -> String {
    let areas = if b.components == 1 {
        "the free space is one area".to_string()
    } else {
        "one per free area; CFB on the largest".to_string()
    };
    if !b.was_needed() {
        return format!("{} ({areas}; the {spacing_m} m lattice alone connects it)", b.components);
    }
    let mut added = Vec::new();
    if b.bridge_edges > 0 {
        added.push(crate::commands::plural(b.bridge_edges, "bridge edge"));
    }
    if b.added_vertices > 0 {
        added.push(format!(
            "{} for areas without one",
            crate::commands::plural_as(b.added_vertices, "vertex", "vertices")
        ));
    }
    format!(
        "{} ({areas}; the {spacing_m} m lattice alone: {}, so bridging added {})",
        b.components,
        crate::commands::plural(b.lattice_components, "piece"),
        added.join(" and ")
    )
}

fn graph_json<'a>(
    name: &'a str,
    truth: &mace_core::TruthGrid,
    spacing_m: f64,
    cfg: &'a SimConfig,
    a: &'a MapAnalysis,
) -> GraphJson<'a> {
    let geom = truth.geometry();
    let vertices = (0..a.graph.vertex_count() as u32)
        .map(|id| {
            let c = a.graph.cell(id);
            let [x_m, y_m] = geom.cell_center_m(c);
            VertexJson { id, cell: [c.x, c.y], x_m, y_m }
        })
        .collect();
    let lattice_edges = a.graph.bridging().lattice_edges;
    let weights = a.graph.g_move().edge_weights();
    let move_edges = a
        .move_edges
        .iter()
        .zip(&a.cfb)
        .zip(weights)
        .enumerate()
        .map(|(k, ((&(u, v), &cfb), &cells))| MoveEdgeJson {
            u,
            v,
            length_m: cells * geom.resolution_m(),
            bridge: k >= lattice_edges,
            cfb,
        })
        .collect();
    GraphJson {
        map: name,
        resolution_m: geom.resolution_m(),
        spacing_m,
        comm: &cfg.comm,
        vertices,
        move_edges,
        comm_edges: &a.comm_edges,
        cfb_top5_mean: a.cfb_top_mean,
        p_encounter: a.p_encounter,
    }
}
