//! `mace map show`: renders a map to a PNG, free white and walls black, `--scale` pixels per
//! cell. `mace map generate`: runs one of the shipped maps' generators with another size or
//! seed (its parameters scaled to the area, `mace_core::mapgen::generate_scaled`) and writes
//! a MovingAI `.map` (for scaling studies and new benchmark worlds).
//!
//! Rendering: A render wider or taller than [`render::MAX_SIDE_PX`] is refused when `--scale` is
//! above 1; at scale 1 the map is shrunk instead by the smallest whole number of cells per
//! pixel that fits, a pixel being black when any of its cells is a wall.

use crate::error::{BadInputExt, bad_input};
use crate::{mapload, render};
use anyhow::Context;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mace map`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: MapCommand,
}

#[derive(Debug, clap::Subcommand)]
enum MapCommand {
    /// Render a map to a PNG image.
    Show(ShowArgs),
    /// Generate a map with a shipped generator (maze, tunnels, tunnels_modified, urban) at
    /// another size or seed, as a MovingAI .map file.
    Generate(GenerateArgs),
}

/// Arguments of `mace map generate`.
#[derive(Debug, clap::Args)]
pub struct GenerateArgs {
    /// Generator: maze, tunnels, tunnels_modified or urban: the shipped map's parameters,
    /// with its feature counts scaled to the area asked for (see maps/README.md).
    #[arg(long, value_name = "NAME")]
    pub generator: String,
    /// Width in metres (= cells) [default: the shipped map's].
    #[arg(long, value_name = "M")]
    pub width_m: Option<u32>,
    /// Height in metres (= cells) [default: the shipped map's].
    #[arg(long, value_name = "M")]
    pub height_m: Option<u32>,
    /// Generator seed [default: the shipped map's].
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// The .map file to write.
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
}

/// Arguments of `mace map show`.
#[derive(Debug, clap::Args)]
pub struct ShowArgs {
    /// A shipped map name, or a .map, .yaml/.yml or .txt file.
    #[arg(long, value_name = "NAME|PATH")]
    pub map: String,
    /// The PNG file to write.
    #[arg(long, value_name = "PATH")]
    pub png: PathBuf,
    /// Pixels per cell side.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub scale: u32,
}

/// Runs `mace map …`.
///
/// # Errors
/// Bad input for a map that cannot be loaded, a render over the size limit or a PNG that
/// cannot be written.
pub fn run(args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    match &args.command {
        MapCommand::Show(show_args) => show(show_args, out),
        MapCommand::Generate(gen_args) => generate(gen_args, out),
    }
}

fn generate(args: &GenerateArgs, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    let name = args.generator.as_str();
    let Some(shipped) = mace_core::mapgen::generate_shipped(name) else {
        return Err(bad_input(format!(
            "unknown generator `{name}` (expected maze, tunnels, tunnels_modified or urban)"
        )));
    };
    let width_m = args.width_m.unwrap_or(shipped.width());
    let height_m = args.height_m.unwrap_or(shipped.height());
    let truth = mace_core::mapgen::generate_scaled(name, width_m, height_m, args.seed)
        .context("a shipped generator")?
        .map_err(|e| bad_input(format!("generator `{name}` at {width_m} x {height_m} m: {e}")))?;
    let text = mace_core::formats::movingai::write(&truth);
    std::fs::write(&args.out, text)
        .bad_input(|| format!("{}: cannot write", args.out.display()))?;
    writeln!(
        out,
        "wrote {}: {} x {} cells, {} free",
        args.out.display(),
        truth.width(),
        truth.height(),
        truth.free_count()
    )?;
    Ok(ExitCode::SUCCESS)
}

fn show(args: &ShowArgs, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    let map = mapload::load(&args.map)?;
    let truth = &map.truth;
    let (w, h) = (truth.width(), truth.height());
    let side_px = u64::from(w.max(h)) * u64::from(args.scale);
    let (img, how) = if side_px <= u64::from(render::MAX_SIDE_PX) {
        (render::truth_to_rgb(truth, args.scale), format!("{} px per cell", args.scale))
    } else if args.scale == 1 {
        let k = w.max(h).div_ceil(render::MAX_SIDE_PX);
        (render::truth_to_rgb_shrunk(truth, k), format!("shrunk, {k} x {k} cells per px"))
    } else {
        return Err(bad_input(format!(
            "--scale {}: map `{}` ({w} x {h} cells) would be {side_px} px across, more than {} px",
            args.scale,
            map.name,
            render::MAX_SIDE_PX
        )));
    };
    let bytes = render::png_bytes(&img).context("encoding the PNG")?;
    std::fs::write(&args.png, bytes)
        .bad_input(|| format!("{}: cannot write", args.png.display()))?;
    writeln!(
        out,
        "wrote {}: {} x {} px ({how}) of map `{}` ({w} x {h} cells, {} m per cell; {})",
        args.png.display(),
        img.width(),
        img.height(),
        map.name,
        truth.geometry().resolution_m(),
        map.source.describe(),
    )?;
    Ok(ExitCode::SUCCESS)
}
