//! The frame every figure is drawn in, so that a figure module holds only its data and its
//! own marks: the white canvas cut into bands (title, an optional legend strip, the body, an
//! optional footnote) with the title and footnote text drawn ([`Frame`], [`Canvas`]), the
//! chart of a body in the house style — margins, label areas, a light grid, tick labels and
//! axis descriptions in the embedded font ([`ChartFrame`], [`Axis`]) — and text placed at
//! a pixel so that it sits where its anchor says ([`draw_text`]).

use super::{Target, draw_err, fonts};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

/// Height of every figure's title band, in pixels.
pub const TITLE_PX: u32 = 56;

/// A drawing area in pixel coordinates.
pub type Area<DB> = DrawingArea<DB, Shift>;

/// A chart with two numeric axes, as [`ChartFrame::draw`] builds it.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A text style in the embedded font.
///
/// plotters truncates the pen position to whole pixels after every glyph, so a string of
/// digits gets uneven gaps unless the digit advance (0.503 × size for this font) is close
/// to a whole number of pixels. Sizes 16, 18, 20, 22, 24, 26 and 28 are; 17, 19, 21 are not
/// ("0.02 0"), which is why the figures use even sizes only.
pub fn text(size_px: f64) -> TextStyle<'static> {
    (fonts::family(), size_px).into_font().color(&BLACK)
}

/// How far to move text down, in pixels, so that it sits where its anchor says. plotters'
/// `ab_glyph` renderer puts the baseline half the font size below the top of the layout
/// box, which draws capitals and digits about a fifth of the size too high on bitmaps
/// (SVG viewers place text themselves and need no correction). Only text the figures place
/// themselves is corrected; axis labels drawn by plotters keep the small offset.
pub fn text_nudge_px(target: Target, size_px: f64, v: VPos) -> i32 {
    if target == Target::Svg {
        return 0;
    }
    let k = match v {
        VPos::Top => 0.12,
        VPos::Center => 0.2,
        VPos::Bottom => 0.0,
    };
    (k * size_px).round() as i32
}

/// Draws `label` in `style` (which gives its size and anchor) with the anchor at pixel `at`
/// of `area`, moved down by [`text_nudge_px`]. For unrotated text only.
pub fn draw_text<DB: DrawingBackend>(
    area: &Area<DB>,
    target: Target,
    label: &str,
    (x, y): (i32, i32),
    style: &TextStyle<'_>,
) -> anyhow::Result<()> {
    let y = y + text_nudge_px(target, style.font.get_size(), style.pos.v_pos);
    area.draw(&Text::new(label, (x, y), style.clone())).map_err(draw_err)
}

/// Width and height in pixels of `label` drawn in `style`.
pub fn text_size(style: &TextStyle<'_>, label: &str) -> anyhow::Result<(u32, u32)> {
    style.font.box_size(label).map_err(|e| anyhow::anyhow!("measuring text: {e}"))
}

/// What a figure's canvas is and how it is cut into bands, top to bottom: the title band
/// ([`TITLE_PX`] high), a legend strip, the body and the footnote band.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Canvas size in pixels (SVG user units).
    pub size: (u32, u32),
    /// The title, centred in its band (empty: the band stays blank).
    title: String,
    /// The title's text size.
    title_px: f64,
    /// Height of the strip under the title for a legend of the whole figure (0: none).
    legend_px: u32,
    /// Height of the footnote band at the bottom (0: none).
    footnote_px: u32,
}

impl Frame {
    /// A `size` canvas with a blank title band and nothing else cut off.
    pub fn new(size: (u32, u32)) -> Frame {
        Frame { size, title: String::new(), title_px: 28.0, legend_px: 0, footnote_px: 0 }
    }

    /// Titled `"<what>: <map>"`, as the figures of one map are; untitled for an empty map.
    pub fn map_title(self, what: &str, map: &str) -> Frame {
        let title = if map.is_empty() { String::new() } else { format!("{what}: {map}") };
        Frame { title, ..self }
    }

    /// Titled `title` (empty: untitled).
    pub fn title(self, title: impl Into<String>) -> Frame {
        Frame { title: title.into(), ..self }
    }

    /// With the title in text of `size_px` (28 unless said).
    pub fn title_size(self, size_px: f64) -> Frame {
        Frame { title_px: size_px, ..self }
    }

    /// With a legend strip `px` high under the title.
    pub fn legend(self, px: u32) -> Frame {
        Frame { legend_px: px, ..self }
    }

    /// With a footnote band `px` high at the bottom.
    pub fn footnote(self, px: u32) -> Frame {
        Frame { footnote_px: px, ..self }
    }
}

/// A figure's canvas, filled white, titled and cut into the bands of its [`Frame`]; what a
/// figure draws its own marks on.
pub struct Canvas<DB: DrawingBackend> {
    /// The whole canvas, for marks placed in canvas pixels.
    pub root: Area<DB>,
    /// What is drawn on (bitmap or SVG).
    pub target: Target,
    /// The strip under the title (empty without a legend).
    pub legend: Area<DB>,
    /// Everything between the legend strip and the footnote band.
    pub body: Area<DB>,
    /// The footnote band (empty without one).
    footnote: Area<DB>,
}

impl<DB: DrawingBackend> Canvas<DB> {
    /// Fills `root` white, draws the title of `frame` and cuts the rest into its bands.
    pub fn new(root: &Area<DB>, target: Target, frame: &Frame) -> anyhow::Result<Canvas<DB>> {
        root.fill(&WHITE).map_err(draw_err)?;
        let (title, rest) = root.split_vertically(TITLE_PX);
        if !frame.title.is_empty() {
            let (w, h) = title.dim_in_pixel();
            let style = text(frame.title_px).pos(Pos::new(HPos::Center, VPos::Center));
            draw_text(&title, target, &frame.title, (w as i32 / 2, h as i32 / 2), &style)?;
        }
        let (legend, rest) = rest.split_vertically(frame.legend_px);
        let (_, rest_h) = rest.dim_in_pixel();
        let (body, footnote) = rest.split_vertically(rest_h - frame.footnote_px);
        Ok(Canvas { root: root.clone(), target, legend, body, footnote })
    }

    /// Draws `notes` in the footnote band as lines of 16 px text from its top left, 22 px
    /// apart.
    pub fn notes<S: AsRef<str>>(&self, notes: &[S]) -> anyhow::Result<()> {
        let style = text(16.0).pos(Pos::new(HPos::Left, VPos::Center));
        for (i, note) in notes.iter().enumerate() {
            draw_text(
                &self.footnote,
                self.target,
                note.as_ref(),
                (16, 14 + 22 * i as i32),
                &style,
            )?;
        }
        Ok(())
    }
}

/// One axis of a chart: its range, how many ticks to ask plotters for, their labels and
/// (optionally) a description of what the axis shows.
pub struct Axis<'a> {
    range: Range<f64>,
    ticks: usize,
    label: &'a dyn Fn(&f64) -> String,
    desc: Option<&'a str>,
}

impl<'a> Axis<'a> {
    /// An axis over `range` with about `ticks` ticks labelled by `label`, undescribed.
    pub fn new(range: Range<f64>, ticks: usize, label: &'a dyn Fn(&f64) -> String) -> Axis<'a> {
        Axis { range, ticks, label, desc: None }
    }

    /// Described by `desc` next to the tick labels.
    pub fn desc(self, desc: &'a str) -> Axis<'a> {
        Axis { desc: Some(desc), ..self }
    }
}

/// How a chart sits in its area and looks: 14 px free on its left, the given margins on the
/// other sides, label areas for the ticks, 18 px tick labels, grid lines at the ticks in a
/// light grey and none between them, and an optional 22 px caption above.
pub struct ChartFrame<'a> {
    caption: Option<&'a str>,
    /// Free pixels above, right of and below the chart.
    margin: (u32, u32, u32),
    /// Height of the x tick-label area, width of the y tick-label area.
    label_area: (u32, u32),
    /// Grey level of the grid lines.
    grid: u8,
    /// Whether the x ticks get vertical grid lines too.
    x_grid: bool,
    /// Text size of the axis descriptions.
    desc_px: f64,
}

impl<'a> ChartFrame<'a> {
    /// A chart with `margin` (top, right, bottom) and `label_area` (x height, y width), a
    /// grid at both axes' ticks in grey 210 and 18 px axis descriptions.
    pub fn new(margin: (u32, u32, u32), label_area: (u32, u32)) -> ChartFrame<'a> {
        ChartFrame { caption: None, margin, label_area, grid: 210, x_grid: true, desc_px: 18.0 }
    }

    /// With `caption` above the chart.
    pub fn caption(self, caption: &'a str) -> ChartFrame<'a> {
        ChartFrame { caption: Some(caption), ..self }
    }

    /// With grid lines in grey `level`.
    pub fn grid(self, level: u8) -> ChartFrame<'a> {
        ChartFrame { grid: level, ..self }
    }

    /// Without vertical grid lines, for an x axis of categories.
    pub fn categories(self) -> ChartFrame<'a> {
        ChartFrame { x_grid: false, ..self }
    }

    /// With axis descriptions in text of `size_px`.
    pub fn desc_size(self, size_px: f64) -> ChartFrame<'a> {
        ChartFrame { desc_px: size_px, ..self }
    }

    /// Builds the chart on `area` with axes `x` and `y` and draws its caption, grid, tick
    /// labels and axis descriptions; the figure draws its marks on what comes back.
    pub fn draw<'c, DB: DrawingBackend>(
        &self,
        area: &'c Area<DB>,
        x: Axis<'_>,
        y: Axis<'_>,
    ) -> anyhow::Result<Chart<'c, DB>> {
        let mut builder = ChartBuilder::on(area);
        if let Some(caption) = self.caption {
            builder.caption(caption, text(22.0));
        }
        let (top, right, bottom) = self.margin;
        let mut chart = builder
            .margin_left(14)
            .margin_right(right)
            .margin_top(top)
            .margin_bottom(bottom)
            .x_label_area_size(self.label_area.0)
            .y_label_area_size(self.label_area.1)
            .build_cartesian_2d(x.range, y.range)
            .map_err(draw_err)?;
        let mut mesh = chart.configure_mesh();
        if !self.x_grid {
            mesh.disable_x_mesh();
        }
        if let Some(desc) = x.desc {
            mesh.x_desc(desc);
        }
        if let Some(desc) = y.desc {
            mesh.y_desc(desc);
        }
        let grid = RGBColor(self.grid, self.grid, self.grid);
        mesh.x_labels(x.ticks)
            .y_labels(y.ticks)
            .x_label_formatter(x.label)
            .y_label_formatter(y.label)
            .label_style(text(18.0))
            .axis_desc_style(text(self.desc_px))
            .bold_line_style(grid)
            .light_line_style(WHITE)
            .draw()
            .map_err(draw_err)?;
        Ok(chart)
    }
}

/// Writes `label` (18 px) centred on `at` in chart coordinates: what a chart without data
/// shows instead of marks.
pub fn draw_empty_note<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    label: &'static str,
    at: (f64, f64),
) -> anyhow::Result<()> {
    let style = text(18.0).pos(Pos::new(HPos::Center, VPos::Center));
    chart.draw_series([Text::new(label, at, style)]).map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pixel rectangles `(x0, y0, x1, y1)` of a canvas's legend strip, body and
    /// footnote band for `frame`.
    fn bands(frame: &Frame) -> [(i32, i32, i32, i32); 3] {
        let (w, h) = frame.size;
        let mut buf = vec![255u8; w as usize * h as usize * 3];
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let canvas = Canvas::new(&root, Target::Bitmap, frame).unwrap();
        let rect = |a: &Area<BitMapBackend<'_>>| {
            let (x, y) = (a.get_pixel_range().0, a.get_pixel_range().1);
            (x.start, y.start, x.end, y.end)
        };
        [rect(&canvas.legend), rect(&canvas.body), rect(&canvas.footnote)]
    }

    #[test]
    fn the_canvas_is_cut_into_title_legend_body_and_footnote() {
        let frame = Frame::new((400, 300)).legend(40).footnote(52);
        assert_eq!(bands(&frame), [(0, 56, 400, 96), (0, 96, 400, 248), (0, 248, 400, 300)]);
        // Without a legend or footnote the body is everything under the title.
        assert_eq!(bands(&Frame::new((400, 300)))[1], (0, 56, 400, 300));
    }

    #[test]
    fn a_figure_of_no_map_has_no_title() {
        assert_eq!(Frame::new((1, 1)).map_title("Coverage", "maze").title, "Coverage: maze");
        assert_eq!(Frame::new((1, 1)).map_title("Coverage", "").title, "");
    }

    #[test]
    fn only_bitmap_text_is_nudged() {
        assert_eq!(text_nudge_px(Target::Svg, 20.0, VPos::Center), 0);
        assert_eq!(text_nudge_px(Target::Bitmap, 20.0, VPos::Center), 4);
        assert_eq!(text_nudge_px(Target::Bitmap, 20.0, VPos::Top), 2);
        assert_eq!(text_nudge_px(Target::Bitmap, 20.0, VPos::Bottom), 0);
    }
}
