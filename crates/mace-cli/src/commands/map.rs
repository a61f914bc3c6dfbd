//! `mace map show`: renders a map to a PNG, free white and walls black, `--scale` pixels per
//! cell. A render wider or taller than [`render::MAX_SIDE_PX`] is refused when `--scale` is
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
    }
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
