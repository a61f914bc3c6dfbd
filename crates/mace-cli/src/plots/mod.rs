//! The paper's result figures (Sec. V, Figs. 3–6) drawn with plotters, each written as a PNG
//! and an SVG from one drawing function generic over the backend. Inputs are plain structs
//! of numbers the caller fills from its trial results; this module computes no statistics
//! (see [`crate::stats`]) and decides no file names beyond `<stem>.png` / `<stem>.svg`.
//!
//! | figure | input, written by | suggested stem |
//! |---|---|---|
//! | Fig. 3, finish steps per strategy (all / worst 25%) | [`FinishPlotInput`], [`write_plot`] | [`FINISH_STEM`] |
//! | Fig. 4, global and shared coverage over time | [`CoveragePlotInput`], [`write_plot`] | [`COVERAGE_STEM`] |
//! | Fig. 5, top-5% CFB edges on the map | [`CfbMapInput`], [`write_cfb_map_plot`] | [`CFB_MAP_STEM`] |
//! | Fig. 6, top-5% CFB mean against `P_encounter` | [`CfbScatterInput`], [`write_plot`] | [`CFB_SCATTER_STEM`] |
//! | window outcomes per strategy (pursued by none / some / all × met / missed) | [`WindowPlotInput`], [`write_plot`] | [`WINDOWS_STEM`] |
//!
//! Every figure is drawn in the one frame of [`frame`] (canvas bands, title, footnote,
//! chart axes and grid); its own module holds only its data and marks. Every figure says on
//! itself what its marks mean (markers, whiskers, bands) and the unit of its axes; step
//! axes carry whole-step ticks only ([`step_tick_label`]).
//!
//! Text uses the embedded font of [`fonts`], so PNGs need no system fonts.

mod cfb;
mod coverage;
mod finish;
pub mod fonts;
mod frame;
mod windows;

pub use cfb::{
    CFB_MAP_STEM, CFB_SCATTER_STEM, CfbEdge, CfbMapInput, CfbScatterInput, CfbScatterPoint,
    write_cfb_map_plot,
};
pub use coverage::{COVERAGE_STEM, CoveragePlotInput};
pub use finish::{FINISH_STEM, FinishPlotInput};
pub use windows::{WINDOWS_STEM, WindowBarGroup, WindowPlotInput};

use anyhow::Context as _;
use frame::{Canvas, Frame};
use image::RgbImage;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Which backend a [`Figure`] is being drawn on, for the few things the two cannot share
/// (an embedded raster image: the bitmap blits it, the SVG gets an `<image>` element).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A PNG's pixel buffer.
    Bitmap,
    /// SVG text.
    Svg,
}

/// One figure, drawable on any plotters backend in the [`Frame`] it asks for.
pub trait Figure {
    /// The canvas size, the title and the bands the canvas is cut into.
    fn frame(&self) -> Frame;

    /// Draws the figure's own marks on `canvas`, which is already titled and cut.
    fn draw<DB: DrawingBackend>(&self, canvas: &Canvas<DB>) -> anyhow::Result<()>;

    /// Rewrites the finished SVG text (the map figure swaps in its raster background here).
    fn finish_svg(&self, svg: String) -> anyhow::Result<String> {
        Ok(svg)
    }
}

/// Turns a plotters error, whose backend error type is generic, into an `anyhow` error.
fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> anyhow::Error {
    anyhow::anyhow!("drawing the plot failed: {e}")
}

/// Renders `fig` into an RGB image.
fn render_rgb(fig: &impl Figure) -> anyhow::Result<RgbImage> {
    fonts::ensure_registered()?;
    let frame = fig.frame();
    let (w, h) = frame.size;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        fig.draw(&Canvas::new(&root, Target::Bitmap, &frame)?)?;
        root.present().map_err(draw_err)?;
    }
    RgbImage::from_raw(w, h, buf).context("plot buffer has the wrong size")
}

/// Renders `fig` as SVG text.
fn render_svg(fig: &impl Figure) -> anyhow::Result<String> {
    fonts::ensure_registered()?;
    let frame = fig.frame();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, frame.size).into_drawing_area();
        fig.draw(&Canvas::new(&root, Target::Svg, &frame)?)?;
        root.present().map_err(draw_err)?;
    }
    fig.finish_svg(svg)
}

/// PNG bytes of `img`.
fn encode_png(img: &RgbImage) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .context("encoding PNG")?;
    Ok(bytes)
}

/// Draws `fig` and writes `<out_dir>/<stem>.png` and `<out_dir>/<stem>.svg` (creating
/// `out_dir`); returns their paths, PNG first.
///
/// # Errors
/// When a file cannot be written or drawing fails; the error names the path.
pub fn write_plot(out_dir: &Path, stem: &str, fig: &impl Figure) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out_dir)
        .with_context(|| format!("creating directory {}", out_dir.display()))?;
    let png_path = out_dir.join(format!("{stem}.png"));
    let svg_path = out_dir.join(format!("{stem}.svg"));
    let png = encode_png(&render_rgb(fig)?)?;
    std::fs::write(&png_path, png).with_context(|| format!("writing {}", png_path.display()))?;
    let svg = render_svg(fig)?;
    std::fs::write(&svg_path, svg).with_context(|| format!("writing {}", svg_path.display()))?;
    Ok(vec![png_path, svg_path])
}

/// The label of a tick on an axis of steps: the whole number, or nothing for a tick that
/// plotters placed between two whole steps (a trial that ends at step 1 would otherwise
/// get the ticks `0 0 0 1 1 1`).
fn step_tick_label(v: &f64) -> String {
    let r = v.round();
    if (v - r).abs() > 1e-6 {
        String::new()
    } else if r == 0.0 {
        "0".to_string()
    } else {
        format!("{r:.0}")
    }
}

/// How many ticks to ask plotters for on a step axis spanning `span` steps: `max`, but no
/// more than there are whole steps in the span.
fn step_tick_count(span: f64, max: usize) -> usize {
    if !span.is_finite() || span <= 0.0 {
        return 2;
    }
    (span.floor() as usize + 1).clamp(2, max.max(2))
}

/// `"; 1 step = 0.5 s"` for a known step duration, else nothing: appended to the
/// description of a step axis.
fn seconds_per_step(step_s: Option<f64>) -> String {
    step_s
        .filter(|s| s.is_finite() && *s > 0.0)
        .map_or(String::new(), |s| format!("; 1 step = {s} s"))
}

/// Okabe–Ito colours (distinguishable with the common colour-vision deficiencies).
const OI_BLUE: RGBColor = RGBColor(0, 114, 178);
const OI_VERMILLION: RGBColor = RGBColor(213, 94, 0);
const OI_GREEN: RGBColor = RGBColor(0, 158, 115);
const OI_ORANGE: RGBColor = RGBColor(230, 159, 0);
const OI_PURPLE: RGBColor = RGBColor(204, 121, 167);
const OI_SKY: RGBColor = RGBColor(86, 180, 233);
const OI_BLACK: RGBColor = RGBColor(0, 0, 0);

/// Colours for strategies other than the three fixed ones, in order of appearance.
const FALLBACK: [RGBColor; 4] = [OI_ORANGE, OI_PURPLE, OI_SKY, OI_BLACK];

/// The colour of each strategy in `names`: MACE blue, Rendezvous vermillion, Opportunistic
/// green (matched case-insensitively), so a strategy looks the same in every figure; any
/// other name takes the next fallback colour.
fn strategy_colours<S: AsRef<str>>(names: impl IntoIterator<Item = S>) -> Vec<RGBColor> {
    let mut next_fallback = 0;
    names
        .into_iter()
        .map(|name| match name.as_ref().to_ascii_lowercase().as_str() {
            "mace" => OI_BLUE,
            "rendezvous" => OI_VERMILLION,
            "opportunistic" => OI_GREEN,
            _ => {
                let c = FALLBACK[next_fallback % FALLBACK.len()];
                next_fallback += 1;
                c
            }
        })
        .collect()
}

/// Number of pixels in `(x0, y0, x1, y1)` (end-exclusive, clipped to the image) whose
/// darkest channel is below 100: text and lines, not white or light grid lines.
#[cfg(test)]
fn dark_pixels(img: &RgbImage, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> usize {
    let (w, h) = img.dimensions();
    let mut n = 0;
    for y in y0..y1.min(h) {
        for x in x0..x1.min(w) {
            let p = img.get_pixel(x, y).0;
            if p.iter().all(|&c| c < 100) {
                n += 1;
            }
        }
    }
    n
}

/// Asserts that `titled` has its title drawn in the title band, that `untitled` (the same
/// figure without a title) has nothing there, and that the two differ nowhere else.
#[cfg(test)]
fn assert_title_band(titled: &RgbImage, untitled: &RgbImage) {
    let (w, h) = titled.dimensions();
    let band = (w / 4, 4, 3 * w / 4, frame::TITLE_PX - 4);
    assert_eq!(dark_pixels(untitled, band), 0, "nothing else lives in the title band");
    let with = dark_pixels(titled, band);
    assert!(with > 300, "title glyphs should darken many pixels, got {with}");
    let body = (0, frame::TITLE_PX + 10, w, h);
    assert_eq!(dark_pixels(titled, body), dark_pixels(untitled, body));
}

/// The text of every `<text>` element of an SVG, trimmed, in document order.
#[cfg(test)]
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_writer_writes_a_png_and_an_svg() {
        let dir = std::env::temp_dir().join(format!("mace-plots-test-{}", std::process::id()));
        let truth = mace_core::formats::ascii::parse("#####\n#...#\n#####\n").unwrap().truth;
        let edge =
            CfbEdge::between_cells(mace_core::Cell::new(1, 1), mace_core::Cell::new(3, 1), 1.0);
        let map =
            CfbMapInput { map: "m".into(), truth: &truth, edges: vec![edge], value_range: None };
        let scatter = CfbScatterInput {
            title: "t".into(),
            points: vec![CfbScatterPoint {
                label: "m".into(),
                p_encounter: 0.1,
                cfb_top5_mean: 0.2,
            }],
        };
        let mut written = Vec::new();
        written.extend(write_plot(&dir, FINISH_STEM, &finish::tests::sample("m")).unwrap());
        written.extend(write_plot(&dir, COVERAGE_STEM, &coverage::tests::sample("m")).unwrap());
        written.extend(write_cfb_map_plot(&dir, CFB_MAP_STEM, &map).unwrap());
        written.extend(write_plot(&dir, CFB_SCATTER_STEM, &scatter).unwrap());
        written.extend(write_plot(&dir, WINDOWS_STEM, &windows::tests::sample("m")).unwrap());
        let names: Vec<String> =
            written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(
            names,
            [
                "finish_steps.png",
                "finish_steps.svg",
                "coverage.png",
                "coverage.svg",
                "cfb_top5.png",
                "cfb_top5.svg",
                "cfb_vs_p_encounter.png",
                "cfb_vs_p_encounter.svg",
                "windows.png",
                "windows.svg",
            ]
        );
        for path in &written {
            if path.extension().is_some_and(|e| e == "png") {
                let img = image::open(path).unwrap().to_rgb8();
                assert!(img.width() >= 500 && img.height() >= 300, "{}", path.display());
            } else {
                let svg = std::fs::read_to_string(path).unwrap();
                assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn unwritable_directory_is_an_error_naming_it() {
        let file = std::env::temp_dir().join(format!("mace-plots-file-{}", std::process::id()));
        std::fs::write(&file, b"not a directory").unwrap();
        let err = write_plot(&file, "x", &finish::tests::sample("m")).unwrap_err();
        assert!(format!("{err:#}").contains(&file.display().to_string()), "{err:#}");
        std::fs::remove_file(&file).unwrap();
    }

    #[test]
    fn step_ticks_are_whole_steps() {
        // plotters' ticks on 0..1: 0, 0.2, … 1.0; only the whole ones get a label.
        let labels: Vec<String> =
            [0.0, 0.2, 0.4, 0.6, 0.8, 1.0].iter().map(step_tick_label).collect();
        assert_eq!(labels, ["0", "", "", "", "", "1"]);
        assert_eq!(step_tick_label(&-0.0), "0");
        assert_eq!(step_tick_label(&6000.0), "6000");
        assert_eq!(step_tick_count(1.0, 8), 2);
        assert_eq!(step_tick_count(3.0, 8), 4);
        assert_eq!(step_tick_count(10_000.0, 8), 8);
        assert_eq!(seconds_per_step(Some(0.5)), "; 1 step = 0.5 s");
        assert_eq!(seconds_per_step(Some(1.0)), "; 1 step = 1 s");
        assert_eq!(seconds_per_step(None), "");
    }

    #[test]
    fn fixed_strategies_keep_their_colours_and_others_differ() {
        let c = strategy_colours(["Opportunistic", "x", "MACE", "y", "rendezvous"]);
        assert_eq!(c[0], OI_GREEN);
        assert_eq!(c[2], OI_BLUE);
        assert_eq!(c[4], OI_VERMILLION);
        assert_eq!((c[1], c[3]), (FALLBACK[0], FALLBACK[1]));
    }
}
