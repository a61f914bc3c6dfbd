//! Figs. 5 and 6 of the paper: the top-5% current-flow-betweenness (CFB) edges drawn on a
//! map, coloured by value, and the scatter of top-5% CFB mean against `P_encounter`, one
//! labelled point per map. Computing CFB is `mace-core`'s business; this file only draws.
//!
//! The map background is a raster (one pixel block per cell, or one pixel per block of
//! cells for big maps, via [`crate::render`]). The PNG blits it; the SVG embeds the same
//! raster as a base64 PNG `<image>` under vector edges, so a 600 × 500 map does not become
//! 300 000 rectangles.

use super::frame::{Area, Axis, Canvas, ChartFrame, Frame, TITLE_PX, draw_text, text, text_size};
use super::{Figure, Target, draw_err, encode_png, write_plot};
use crate::render::{OCCUPIED_RGB, truth_to_rgb, truth_to_rgb_shrunk};
use anyhow::Context as _;
use base64::Engine as _;
use image::{Rgb, RgbImage};
use mace_core::{Cell, TruthGrid};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// Suggested file stem for Fig. 5: `cfb_top5.png` / `.svg` (one per map, e.g.
/// `cfb_top5_maze`).
pub const CFB_MAP_STEM: &str = "cfb_top5";
/// Suggested file stem for Fig. 6: `cfb_vs_p_encounter.png` / `.svg`.
pub const CFB_SCATTER_STEM: &str = "cfb_vs_p_encounter";

/// One edge to draw, in cell coordinates: cell `(x, y)` covers `[x, x+1) × [y, y+1)` with
/// row 0 on top, so the centre of a cell is `(x + 0.5, y + 0.5)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfbEdge {
    /// One end.
    pub from: (f64, f64),
    /// The other end.
    pub to: (f64, f64),
    /// The edge's current-flow betweenness.
    pub value: f64,
}

impl CfbEdge {
    /// The edge between the centres of cells `a` and `b`.
    pub fn between_cells(a: Cell, b: Cell, value: f64) -> CfbEdge {
        let centre = |c: Cell| (c.x as f64 + 0.5, c.y as f64 + 0.5);
        CfbEdge { from: centre(a), to: centre(b), value }
    }
}

/// What Fig. 5 shows for one map.
#[derive(Debug, Clone)]
pub struct CfbMapInput<'a> {
    /// Map name, shown in the title (empty: no title).
    pub map: String,
    /// The map drawn underneath: free white, walls grey.
    pub truth: &'a TruthGrid,
    /// The edges to draw (normally the top 5% by CFB); higher values are drawn on top.
    pub edges: Vec<CfbEdge>,
    /// The values at the two ends of the colour scale. `None`: the edges' own min and max,
    /// so each map uses the whole scale (the colour bar shows the values). A range shared
    /// across maps makes a map whose values are all low one colour.
    pub value_range: Option<(f64, f64)>,
}

/// Draws Fig. 5 for one map and writes `<out_dir>/<stem>.png` and `.svg`; returns the paths.
///
/// # Errors
/// When a file cannot be written or drawing fails.
pub fn write_cfb_map_plot(
    out_dir: &Path,
    stem: &str,
    input: &CfbMapInput<'_>,
) -> anyhow::Result<Vec<PathBuf>> {
    write_plot(out_dir, stem, &MapFigure::new(input)?)
}

/// One point of Fig. 6.
#[derive(Debug, Clone, PartialEq)]
pub struct CfbScatterPoint {
    /// The label written next to the point (the map name).
    pub label: String,
    /// `|E_comm| / C(|V|, 2)` of the map.
    pub p_encounter: f64,
    /// Mean CFB of the map's top 5% of edges.
    pub cfb_top5_mean: f64,
}

/// What Fig. 6 shows.
#[derive(Debug, Clone, PartialEq)]
pub struct CfbScatterInput {
    /// Title (empty: none).
    pub title: String,
    /// One point per map.
    pub points: Vec<CfbScatterPoint>,
}

// ---------------------------------------------------------------------------------------
// Colour scale.

/// Matplotlib's "plasma" at 0.0, 0.1, …, 0.8. The scale stops at 0.8 because the yellow
/// end vanishes on the white free space the edges are drawn over.
const PLASMA: [(u8, u8, u8); 9] = [
    (0x0d, 0x08, 0x87),
    (0x41, 0x04, 0x9d),
    (0x6a, 0x00, 0xa8),
    (0x8f, 0x0d, 0xa4),
    (0xb1, 0x2a, 0x90),
    (0xcc, 0x47, 0x78),
    (0xe1, 0x64, 0x62),
    (0xf2, 0x84, 0x4b),
    (0xfc, 0xa6, 0x36),
];

/// The colour of `t` in `[0, 1]` (clamped; NaN counts as 0), linearly between anchors.
fn colour_at(t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let pos = t * (PLASMA.len() - 1) as f64;
    let i = (pos.floor() as usize).min(PLASMA.len() - 2);
    let f = pos - i as f64;
    let (a, b) = (PLASMA[i], PLASMA[i + 1]);
    let mix = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The colour-scale ends: the given range, else the edges' finite min and max; a range of
/// zero width is widened so every edge maps to the middle of the scale.
fn value_range(edges: &[CfbEdge], given: Option<(f64, f64)>) -> (f64, f64) {
    let (lo, hi) = given.unwrap_or_else(|| {
        edges
            .iter()
            .map(|e| e.value)
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    if hi - lo > f64::EPSILON * hi.abs().max(1.0) {
        (lo, hi)
    } else {
        let half = (hi.abs() * 0.05).max(1e-12);
        (lo - half, hi + half)
    }
}

/// Decimals that tell ticks `span / 5` apart (0 for spans of 5 or more, at most 8).
fn tick_decimals(span: f64) -> usize {
    if !(span.is_finite() && span > 0.0) {
        return 2;
    }
    (-(span / 5.0).log10()).ceil().clamp(0.0, 8.0) as usize
}

// ---------------------------------------------------------------------------------------
// Fig. 5: edges on the map.

/// Wall colour of the background: grey rather than black, so the dark end of the colour
/// scale stays visible where an edge runs along a wall.
const WALL_RGB: Rgb<u8> = Rgb([150, 150, 150]);
/// The SVG placeholder's fill, replaced by the embedded raster after drawing. No other
/// element of the figure uses it.
const PLACEHOLDER: RGBColor = RGBColor(1, 2, 3);
const PLACEHOLDER_HEX: &str = "#010203";

const MARGIN_PX: u32 = 24;
/// Gap between the map and the colour bar.
const BAR_GAP_PX: u32 = 28;
const BAR_W_PX: u32 = 26;
/// From the bar's right edge to its tick labels.
const BAR_LABEL_GAP_PX: u32 = 9;
/// Room for the rotated caption right of the tick labels.
const BAR_CAPTION_PX: u32 = 44;
const BAR_LABEL_SIZE: f64 = 16.0;
/// The largest map raster, so the figure stays about a screen in size.
const MAP_MAX_PX: (f64, f64) = (960.0, 780.0);

/// Fig. 5, laid out: the map raster and where everything goes.
#[derive(Debug)]
struct MapFigure<'a> {
    input: &'a CfbMapInput<'a>,
    raster: RgbImage,
    /// Pixels per cell of the raster (below 1 for shrunk maps).
    px_per_cell: f64,
    range: (f64, f64),
    /// The colour bar's tick labels, bottom to top, and the widest one's width in pixels.
    bar_labels: Vec<String>,
    bar_label_w: u32,
}

impl<'a> MapFigure<'a> {
    fn new(input: &'a CfbMapInput<'a>) -> anyhow::Result<MapFigure<'a>> {
        let (w, h) = (input.truth.width().max(1) as f64, input.truth.height().max(1) as f64);
        let fit = (MAP_MAX_PX.0 / w).min(MAP_MAX_PX.1 / h);
        let (mut raster, px_per_cell) = if fit >= 1.0 {
            let scale = fit.floor() as u32;
            (truth_to_rgb(input.truth, scale), scale as f64)
        } else {
            let cells_per_px = (1.0 / fit).ceil() as u32;
            (truth_to_rgb_shrunk(input.truth, cells_per_px), 1.0 / cells_per_px as f64)
        };
        for p in raster.pixels_mut() {
            if *p == OCCUPIED_RGB {
                *p = WALL_RGB;
            }
        }
        let range = value_range(&input.edges, input.value_range);
        let decimals = tick_decimals(range.1 - range.0);
        let bar_labels: Vec<String> = (0..=4)
            .map(|k| range.0 + (range.1 - range.0) * k as f64 / 4.0)
            .map(|v| format!("{v:.decimals$}"))
            .collect();
        // The canvas is sized before drawing, so the labels are measured here.
        super::fonts::ensure_registered()?;
        let style = text(BAR_LABEL_SIZE);
        let mut bar_label_w = 0;
        for label in &bar_labels {
            bar_label_w = bar_label_w.max(text_size(&style, label)?.0);
        }
        Ok(MapFigure { input, raster, px_per_cell, range, bar_labels, bar_label_w })
    }

    /// Top-left corner of the map raster on the canvas.
    fn map_origin(&self) -> (i32, i32) {
        (MARGIN_PX as i32, TITLE_PX as i32)
    }

    /// The `<image>` element that replaces the placeholder in the SVG.
    fn svg_image(&self) -> anyhow::Result<String> {
        let png = encode_png(&self.raster)?;
        let (x, y) = self.map_origin();
        let (w, h) = self.raster.dimensions();
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        Ok(format!(
            "<image x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" \
             preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" \
             href=\"data:image/png;base64,{data}\"/>"
        ))
    }
}

impl Figure for MapFigure<'_> {
    fn frame(&self) -> Frame {
        let (w, h) = self.raster.dimensions();
        let bar_area = BAR_GAP_PX + BAR_W_PX + BAR_LABEL_GAP_PX + self.bar_label_w + BAR_CAPTION_PX;
        let size =
            ((MARGIN_PX + w + bar_area + MARGIN_PX).max(560), (TITLE_PX + h + MARGIN_PX).max(360));
        Frame::new(size)
            .map_title("Top 5% current-flow betweenness edges", &self.input.map)
            .title_size(26.0)
    }

    fn draw<DB: DrawingBackend>(&self, canvas: &Canvas<DB>) -> anyhow::Result<()> {
        let (root, target) = (&canvas.root, canvas.target);
        let (x0, y0) = self.map_origin();
        let (w, h) = self.raster.dimensions();
        match target {
            Target::Bitmap => {
                let element =
                    BitMapElement::with_ref((x0, y0), (w, h), self.raster.as_raw().as_slice())
                        .context("map raster has the wrong size")?;
                root.draw(&element).map_err(draw_err)?;
            }
            Target::Svg => {
                let corners = [(x0, y0), (x0 + w as i32, y0 + h as i32)];
                root.draw(&Rectangle::new(corners, PLACEHOLDER.filled())).map_err(draw_err)?;
            }
        }
        let frame = [(x0 - 1, y0 - 1), (x0 + w as i32, y0 + h as i32)];
        root.draw(&Rectangle::new(frame, BLACK.stroke_width(1))).map_err(draw_err)?;

        // Lowest first, so the most central edges are never hidden under weaker ones.
        let mut edges: Vec<&CfbEdge> = self.input.edges.iter().collect();
        edges.sort_by(|a, b| a.value.total_cmp(&b.value));
        let (lo, hi) = self.range;
        let width = (self.px_per_cell * 0.8).clamp(2.0, 6.0).round() as u32;
        let to_px = |(x, y): (f64, f64)| {
            (x0 + (x * self.px_per_cell).round() as i32, y0 + (y * self.px_per_cell).round() as i32)
        };
        let map_area = root.clone().shrink((x0 as u32, y0 as u32), (w, h));
        for e in edges {
            let colour = colour_at((e.value - lo) / (hi - lo));
            let (a, b) = (to_px(e.from), to_px(e.to));
            // `map_area` clips to the map, so edges outside the grid cannot spill onto the
            // colour bar; its coordinates are relative to its own corner.
            let rel = |(x, y): (i32, i32)| (x - x0, y - y0);
            map_area
                .draw(&PathElement::new(vec![rel(a), rel(b)], colour.stroke_width(width)))
                .map_err(draw_err)?;
        }
        self.draw_colour_bar(root, target, (x0 + (w + BAR_GAP_PX) as i32, y0), h)
    }

    fn finish_svg(&self, svg: String) -> anyhow::Result<String> {
        let fill = format!("fill=\"{PLACEHOLDER_HEX}\"");
        let at = svg.find(&fill).context("SVG map placeholder missing")?;
        let start = svg[..at].rfind("<rect").context("SVG map placeholder is not a rect")?;
        let end = at + svg[at..].find("/>").context("SVG map placeholder is not closed")? + 2;
        Ok(format!("{}{}{}", &svg[..start], self.svg_image()?, &svg[end..]))
    }
}

impl MapFigure<'_> {
    /// A vertical colour bar with its top-left corner at `(x, y)`: the scale from `lo`
    /// (bottom) to `hi` (top), five tick labels and a rotated caption.
    fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        root: &Area<DB>,
        target: Target,
        (x, y): (i32, i32),
        map_h: u32,
    ) -> anyhow::Result<()> {
        let bar_h = map_h.clamp(200, 520) as i32;
        let y = y + (map_h as i32 - bar_h).max(0) / 2;
        let strips = 100;
        for s in 0..strips {
            // Strip 0 is at the top and shows the highest value.
            let t = 1.0 - (s as f64 + 0.5) / strips as f64;
            let top = y + bar_h * s / strips;
            let bottom = y + bar_h * (s + 1) / strips;
            let rect =
                Rectangle::new([(x, top), (x + BAR_W_PX as i32, bottom)], colour_at(t).filled());
            root.draw(&rect).map_err(draw_err)?;
        }
        let frame = [(x, y), (x + BAR_W_PX as i32, y + bar_h)];
        root.draw(&Rectangle::new(frame, BLACK.stroke_width(1))).map_err(draw_err)?;

        let style = text(BAR_LABEL_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
        let label_x = x + (BAR_W_PX + BAR_LABEL_GAP_PX) as i32;
        for (k, label) in self.bar_labels.iter().enumerate() {
            let ty = y + bar_h - bar_h * k as i32 / 4;
            let tick = [(x + BAR_W_PX as i32, ty), (x + BAR_W_PX as i32 + 5, ty)];
            root.draw(&PathElement::new(tick.to_vec(), BLACK)).map_err(draw_err)?;
            draw_text(root, target, label, (label_x, ty), &style)?;
        }
        let caption = text(18.0)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let cx = label_x + self.bar_label_w as i32 + BAR_CAPTION_PX as i32 / 2;
        root.draw(&Text::new("current-flow betweenness", (cx, y + bar_h / 2), caption))
            .map_err(draw_err)?;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Fig. 6: the scatter.

const SCATTER_GREEN: RGBColor = RGBColor(0, 140, 70);

impl Figure for CfbScatterInput {
    fn frame(&self) -> Frame {
        Frame::new((820, 640)).title(self.title.as_str()).title_size(24.0)
    }

    fn draw<DB: DrawingBackend>(&self, canvas: &Canvas<DB>) -> anyhow::Result<()> {
        let (root, target) = (&canvas.root, canvas.target);
        let finite: Vec<&CfbScatterPoint> = self
            .points
            .iter()
            .filter(|p| p.p_encounter.is_finite() && p.cfb_top5_mean.is_finite())
            .collect();
        let x_range = padded_range(finite.iter().map(|p| p.p_encounter));
        let y_range = padded_range(finite.iter().map(|p| p.cfb_top5_mean));
        let (xd, yd) = (tick_decimals(x_range.1 - x_range.0), tick_decimals(y_range.1 - y_range.0));
        let mut chart = ChartFrame::new((10, 30, 10), (70, 90)).grid(215).desc_size(20.0).draw(
            &canvas.body,
            Axis::new(x_range.0..x_range.1, 6, &|x: &f64| format!("{x:.xd$}")).desc("P_encounter"),
            Axis::new(y_range.0..y_range.1, 6, &|y: &f64| format!("{y:.yd$}"))
                .desc("top-5% CFB mean"),
        )?;

        // Both metrics grow where chance meetings are likelier; the paper marks that
        // direction with green arrows along the axes.
        // The x arrow sits under the right end of the tick labels, the y arrow left of the top
        // of the y tick labels, both clear of the centred axis descriptions.
        let (px, py) = chart.plotting_area().get_pixel_range();
        let arrow = SCATTER_GREEN.stroke_width(3);
        let xa = (px.end - 90, py.end + 56);
        draw_arrow(root, xa, (px.end, xa.1), arrow)?;
        let ya = (px.start - 76, py.start + 160);
        draw_arrow(root, ya, (ya.0, py.start), arrow)?;
        let note = text(16.0).color(&SCATTER_GREEN).pos(Pos::new(HPos::Right, VPos::Center));
        draw_text(root, target, "better for opportunistic", (xa.0 - 8, xa.1), &note)?;
        let note_up = text(16.0)
            .color(&SCATTER_GREEN)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let at = (ya.0 - 14, (ya.1 + py.start) / 2);
        root.draw(&Text::new("better for opportunistic", at, note_up)).map_err(draw_err)?;

        let dot = RGBColor(40, 40, 40);
        chart
            .draw_series(
                finite
                    .iter()
                    .map(|p| Circle::new((p.p_encounter, p.cfb_top5_mean), 7, dot.filled())),
            )
            .map_err(draw_err)?;
        let centres: Vec<(i32, i32)> =
            finite.iter().map(|p| chart.backend_coord(&(p.p_encounter, p.cfb_top5_mean))).collect();
        let label_style = text(18.0);
        let mut placed: Vec<Boxed> =
            centres.iter().map(|&(x, y)| (x - 8, y - 8, x + 8, y + 8)).collect();
        for (p, &(cx, cy)) in finite.iter().zip(&centres) {
            let (tw, th) = text_size(&label_style, &p.label)?;
            let (tw, th) = (tw as i32, th as i32);
            let spot = place_label((cx, cy), (tw, th), (&px, &py), &placed);
            placed.push(spot);
            let style = label_style.clone().pos(Pos::new(HPos::Left, VPos::Top));
            draw_text(root, target, &p.label, (spot.0, spot.1), &style)?;
        }
        Ok(())
    }
}

/// A pixel box `(x0, y0, x1, y1)`.
type Boxed = (i32, i32, i32, i32);

/// Where a `size` label goes next to the point at `c`: right of it, else left, above or
/// below, taking the first spot inside the plot that overlaps no earlier label or point
/// (the first spot inside the plot if every spot collides).
fn place_label(
    (cx, cy): (i32, i32),
    (tw, th): (i32, i32),
    (px, py): (&std::ops::Range<i32>, &std::ops::Range<i32>),
    placed: &[Boxed],
) -> Boxed {
    let gap = 12;
    let candidates = [
        (cx + gap, cy - th / 2),
        (cx - gap - tw, cy - th / 2),
        (cx - tw / 2, cy - gap - th - 4),
        (cx - tw / 2, cy + gap),
        (cx + gap, cy - gap - th),
        (cx + gap, cy + gap / 2),
        (cx - gap - tw, cy - gap - th),
        (cx - gap - tw, cy + gap / 2),
    ];
    let boxes = candidates.map(|(x, y)| (x, y, x + tw, y + th + 4));
    let inside = |b: &Boxed| b.0 >= px.start && b.2 <= px.end && b.1 >= py.start && b.3 <= py.end;
    let free =
        |b: &Boxed| placed.iter().all(|q| b.2 <= q.0 || q.2 <= b.0 || b.3 <= q.1 || q.3 <= b.1);
    boxes
        .iter()
        .find(|b| inside(b) && free(b))
        .or_else(|| boxes.iter().find(|b| inside(b)))
        .copied()
        .unwrap_or(boxes[0])
}

/// An axis range covering `values` with room for labels: 15% of the span on each side
/// (10% of the value for a single point), not below 0 since both metrics are non-negative.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { (hi - lo) * 0.15 } else { (hi.abs() * 0.1).max(1e-6) };
    let start = if lo >= 0.0 { (lo - pad).max(0.0) } else { lo - pad };
    (start, hi + pad)
}

/// A straight arrow from `from` to `to` with a filled head at `to`.
fn draw_arrow<DB: DrawingBackend>(
    root: &Area<DB>,
    from: (i32, i32),
    to: (i32, i32),
    style: ShapeStyle,
) -> anyhow::Result<()> {
    root.draw(&PathElement::new(vec![from, to], style)).map_err(draw_err)?;
    let (dx, dy) = ((to.0 - from.0) as f64, (to.1 - from.1) as f64);
    let len = (dx * dx + dy * dy).sqrt().max(1.0);
    let (ux, uy) = (dx / len, dy / len);
    let (head, half) = (14.0, 7.0);
    let base = (to.0 as f64 - ux * head, to.1 as f64 - uy * head);
    let left = ((base.0 - uy * half).round() as i32, (base.1 + ux * half).round() as i32);
    let right = ((base.0 + uy * half).round() as i32, (base.1 - ux * half).round() as i32);
    root.draw(&Polygon::new(vec![to, left, right], style.color.filled())).map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{assert_title_band, render_rgb, render_svg};
    use super::*;
    use mace_core::formats::ascii;

    fn corridor_map() -> TruthGrid {
        ascii::parse(
            "##########\n\
             #........#\n\
             #.######.#\n\
             #........#\n\
             ##########\n",
        )
        .unwrap()
        .truth
    }

    fn edges() -> Vec<CfbEdge> {
        vec![
            CfbEdge::between_cells(Cell::new(1, 1), Cell::new(8, 1), 0.2),
            CfbEdge::between_cells(Cell::new(1, 3), Cell::new(8, 3), 0.9),
        ]
    }

    #[test]
    fn colour_scale_runs_from_dark_blue_to_orange_and_clamps() {
        assert_eq!(colour_at(0.0), RGBColor(0x0d, 0x08, 0x87));
        assert_eq!(colour_at(1.0), RGBColor(0xfc, 0xa6, 0x36));
        assert_eq!(colour_at(-3.0), colour_at(0.0));
        assert_eq!(colour_at(f64::NAN), colour_at(0.0));
        assert_eq!(colour_at(7.0), colour_at(1.0));
        // Halfway between the first two anchors.
        assert_eq!(colour_at(0.0625), RGBColor(0x27, 0x06, 0x92));
    }

    #[test]
    fn value_range_defaults_and_degenerate_cases() {
        assert_eq!(value_range(&edges(), None), (0.2, 0.9));
        assert_eq!(value_range(&edges(), Some((0.0, 2.0))), (0.0, 2.0));
        assert_eq!(value_range(&[], None), (0.0, 1.0));
        let one = [CfbEdge { from: (0.0, 0.0), to: (1.0, 1.0), value: 2.0 }];
        let (lo, hi) = value_range(&one, None);
        assert!(lo < 2.0 && hi > 2.0);
    }

    #[test]
    fn edges_are_drawn_on_the_map_at_their_cells() {
        let truth = corridor_map();
        let input =
            CfbMapInput { map: "loop".into(), truth: &truth, edges: edges(), value_range: None };
        let fig = MapFigure::new(&input).unwrap();
        // 10 × 5 cells fit 96 px per cell into 960 × 780.
        assert_eq!(fig.px_per_cell, 96.0);
        let img = render_rgb(&fig).unwrap();
        let (x0, y0) = fig.map_origin();
        let px = |cx: f64, cy: f64| {
            let p = img.get_pixel(
                (x0 as f64 + cx * fig.px_per_cell) as u32,
                (y0 as f64 + cy * fig.px_per_cell) as u32,
            );
            RGBColor(p[0], p[1], p[2])
        };
        // The high edge runs along row 3 in the top colour, the low one along row 1.
        assert_eq!(px(4.5, 3.5), colour_at(1.0));
        assert_eq!(px(4.5, 1.5), colour_at(0.0));
        // Walls are grey, free space without an edge white.
        assert_eq!(px(4.5, 2.5), RGBColor(WALL_RGB[0], WALL_RGB[1], WALL_RGB[2]));
        assert_eq!(px(4.5, 1.2), WHITE);
        // The title is text in the embedded font.
        let untitled = CfbMapInput { map: String::new(), ..input.clone() };
        assert_title_band(&img, &render_rgb(&MapFigure::new(&untitled).unwrap()).unwrap());
    }

    #[test]
    fn svg_embeds_the_map_and_keeps_edges_as_vectors() {
        let truth = corridor_map();
        let input =
            CfbMapInput { map: "loop".into(), truth: &truth, edges: edges(), value_range: None };
        let svg = render_svg(&MapFigure::new(&input).unwrap()).unwrap();
        assert!(!svg.contains(PLACEHOLDER_HEX));
        assert_eq!(svg.matches("<image ").count(), 1);
        assert!(svg.contains("href=\"data:image/png;base64,"));
        assert!(svg.contains("#FCA636"), "top edge colour as a vector line");
        assert!(svg.contains("current-flow betweenness"));
        // The image sits under the edges: it comes first in the document.
        assert!(svg.find("<image ").unwrap() < svg.find("#FCA636").unwrap());
    }

    #[test]
    fn big_maps_are_shrunk_to_fit() {
        let truth = ascii::parse(&(".".repeat(1920) + "\n").repeat(10)).unwrap().truth;
        let input =
            CfbMapInput { map: String::new(), truth: &truth, edges: vec![], value_range: None };
        let fig = MapFigure::new(&input).unwrap();
        assert_eq!(fig.px_per_cell, 0.5);
        assert_eq!(fig.raster.dimensions(), (960, 5));
    }

    #[test]
    fn labels_avoid_each_other_and_stay_inside() {
        let (px, py) = (0..400, 0..300);
        let first = place_label((100, 100), (60, 20), (&px, &py), &[]);
        assert_eq!(first.0, 112, "right of the point");
        // A second point just below gets a spot that does not overlap the first label.
        let second = place_label((100, 110), (60, 20), (&px, &py), &[first]);
        let overlap = !(second.2 <= first.0
            || first.2 <= second.0
            || second.3 <= first.1
            || first.3 <= second.1);
        assert!(!overlap, "{first:?} vs {second:?}");
        // Near the right edge the label goes left.
        let right = place_label((390, 150), (60, 20), (&px, &py), &[]);
        assert!(right.2 <= 400, "{right:?}");
    }

    #[test]
    fn scatter_labels_every_point() {
        let input = CfbScatterInput {
            title: "Map suitability for opportunistic exploration".into(),
            points: vec![
                CfbScatterPoint { label: "maze".into(), p_encounter: 0.031, cfb_top5_mean: 0.012 },
                CfbScatterPoint {
                    label: "tunnels".into(),
                    p_encounter: 0.018,
                    cfb_top5_mean: 0.041,
                },
            ],
        };
        let svg = render_svg(&input).unwrap();
        for want in ["maze", "tunnels", "P_encounter", "top-5% CFB mean", "better for"] {
            assert!(svg.contains(want), "missing {want}");
        }
        assert!(render_rgb(&input).is_ok());
        let empty = CfbScatterInput { title: String::new(), points: vec![] };
        assert!(render_svg(&empty).is_ok());
    }
}
