//! The window-outcome figure for one map: per strategy, the communication windows (MACE) or
//! meetings (Rendezvous) per trial in three bars — pursued by no robot, by some (one of a
//! pair) and by all (both) — each split into met (solid), missed (pale) and still open when
//! the trial ended (outlined). The counting is [`crate::windows_report`]'s; this file only
//! draws.

use super::frame::{
    Area, Axis, Canvas, ChartFrame, Frame, draw_empty_note, draw_text, text, text_size,
};
use super::{Figure, Target, draw_err, strategy_colours};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Suggested file stem: `windows_<map>.png` / `.svg`.
pub const WINDOWS_STEM: &str = "windows";

/// One strategy's bars.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowBarGroup {
    /// Shown under the group (e.g. `MACE windows`, `Rendezvous meetings`).
    pub label: String,
    /// The strategy's label, which picks its colour.
    pub strategy: String,
    /// Under each bar: the three pursuit cases (`none`, `one`, `both` for a pair).
    pub case_labels: [String; 3],
    /// Per trial, `[case][met, missed, open at end]`.
    pub per_trial: [[f64; 3]; 3],
}

/// What the figure shows for one map.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowPlotInput {
    /// Map name, shown in the title (empty: no title).
    pub map: String,
    /// One group per strategy (and kind), left to right.
    pub groups: Vec<WindowBarGroup>,
}

const LEGEND_PX: u32 = 40;
const FOOTNOTE_PX: u32 = 58;
/// Bars per group plus one bar's width of gap.
const SLOTS: f64 = 4.0;
const BAR_HALF: f64 = 0.4;
/// Colour of the "open at end" part's fill.
const OPEN_FILL: RGBColor = WHITE;

impl Figure for WindowPlotInput {
    fn frame(&self) -> Frame {
        Frame::new((360 + 300 * self.groups.len().max(1) as u32, 700))
            .map_title("Communication windows and meetings", &self.map)
            .legend(LEGEND_PX)
            .footnote(FOOTNOTE_PX)
    }

    fn draw<DB: DrawingBackend>(&self, canvas: &Canvas<DB>) -> anyhow::Result<()> {
        draw_legend(&canvas.legend, canvas.target)?;

        let k = self.groups.len();
        let totals: Vec<f64> =
            self.groups.iter().flat_map(|g| g.per_trial.iter().map(|c| c.iter().sum())).collect();
        let top = totals.iter().copied().fold(0.0f64, f64::max);
        let y_max = if top > 0.0 { top * 1.18 } else { 1.0 };
        let x_max = (k.max(1) as f64) * SLOTS - 1.0 - 0.4;
        let case_at = |x: &f64| -> String {
            let i = x.round();
            if (x - i).abs() > 1e-6 || i < 0.0 {
                return String::new();
            }
            let (g, c) = ((i / SLOTS).floor() as usize, (i as usize) % SLOTS as usize);
            match self.groups.get(g) {
                Some(group) if c < 3 => group.case_labels[c].clone(),
                _ => String::new(),
            }
        };
        let decimals = if y_max < 5.0 { 1 } else { 0 };
        let mut chart = ChartFrame::new((6, 28, 4), (70, 76)).categories().draw(
            &canvas.body,
            Axis::new(-0.6..x_max, (k.max(1) as f64 * SLOTS) as usize + 1, &case_at),
            Axis::new(0.0..y_max, 6, &|y: &f64| format!("{y:.decimals$}"))
                .desc("per trial (windows or meetings)"),
        )?;

        if k == 0 {
            draw_empty_note(&mut chart, "no windows or meetings", (x_max / 2.0, y_max / 2.0))?;
        }
        let colours = strategy_colours(self.groups.iter().map(|g| g.strategy.as_str()));
        for (g, (group, &colour)) in self.groups.iter().zip(&colours).enumerate() {
            for (c, parts) in group.per_trial.iter().enumerate() {
                let x = g as f64 * SLOTS + c as f64;
                let (l, r) = (x - BAR_HALF, x + BAR_HALF);
                let mut base = 0.0;
                let fills = [colour.filled(), colour.mix(0.3).filled(), OPEN_FILL.filled()];
                for (part, fill) in parts.iter().zip(fills) {
                    if *part <= 0.0 {
                        continue;
                    }
                    let rect = Rectangle::new([(l, base), (r, base + part)], fill);
                    let edge =
                        Rectangle::new([(l, base), (r, base + part)], colour.stroke_width(2));
                    chart.draw_series([rect, edge]).map_err(draw_err)?;
                    base += part;
                }
                let style = text(16.0).pos(Pos::new(HPos::Center, VPos::Bottom));
                let label =
                    EmptyElement::at((x, base)) + Text::new(format!("{base:.1}"), (0, -4), style);
                chart.draw_series([label]).map_err(draw_err)?;
            }
            // The group's name under its three case labels.
            let (cx, cy) = chart.backend_coord(&(g as f64 * SLOTS + 1.0, 0.0));
            let style = text(20.0).pos(Pos::new(HPos::Center, VPos::Top));
            draw_text(&canvas.root, canvas.target, &group.label, (cx, cy + 36), &style)?;
        }

        let notes = [
            "Bars: mean per trial, by how many of the window's robots pursued it (a pair: none / one / both;",
            "a meeting: none / some / all of the team). Label: the bar's total.",
        ];
        canvas.notes(&notes)
    }
}

/// Swatches for met / missed / open at end, in neutral grey (each strategy's bars use its
/// own colour the same way).
fn draw_legend<DB: DrawingBackend>(area: &Area<DB>, target: Target) -> anyhow::Result<()> {
    let grey = RGBColor(90, 90, 90);
    let items = [
        ("met", grey.filled()),
        ("missed", grey.mix(0.3).filled()),
        ("open when the trial ended", OPEN_FILL.filled()),
    ];
    let style = text(18.0).pos(Pos::new(HPos::Left, VPos::Center));
    let mut x = 100;
    let y = LEGEND_PX as i32 / 2;
    for (label, fill) in items {
        let corners = [(x, y - 9), (x + 26, y + 9)];
        area.draw(&Rectangle::new(corners, fill)).map_err(draw_err)?;
        area.draw(&Rectangle::new(corners, grey.stroke_width(2))).map_err(draw_err)?;
        draw_text(area, target, label, (x + 34, y), &style)?;
        let (tw, _) = text_size(&style, label)?;
        x += 34 + tw as i32 + 36;
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::{assert_title_band, render_rgb, render_svg, svg_texts};
    use super::*;

    pub(crate) fn sample(map: &str) -> WindowPlotInput {
        let pair = ["none", "one", "both"].map(String::from);
        WindowPlotInput {
            map: map.to_string(),
            groups: vec![
                WindowBarGroup {
                    label: "MACE windows".into(),
                    strategy: "MACE".into(),
                    case_labels: pair,
                    per_trial: [[1.0, 12.0, 0.2], [0.5, 3.0, 0.0], [2.0, 0.5, 0.1]],
                },
                WindowBarGroup {
                    label: "Rendezvous meetings".into(),
                    strategy: "Rendezvous".into(),
                    case_labels: ["none", "some", "all"].map(String::from),
                    per_trial: [[0.0; 3], [0.0, 0.5, 0.0], [5.5, 0.2, 0.0]],
                },
            ],
        }
    }

    #[test]
    fn svg_names_groups_cases_and_totals() {
        let svg = render_svg(&sample("maze")).unwrap();
        let texts = svg_texts(&svg);
        for want in [
            "Communication windows and meetings: maze",
            "MACE windows",
            "Rendezvous meetings",
            "both",
            "some",
            "13.2",
            "open when the trial ended",
        ] {
            assert!(texts.iter().any(|t| t == want), "missing {want}: {texts:?}");
        }
        assert!(svg.contains("#0072B2") || svg.contains("#0072b2"), "MACE blue");
    }

    #[test]
    fn title_band_and_empty_input() {
        assert_title_band(&render_rgb(&sample("maze")).unwrap(), &render_rgb(&sample("")).unwrap());
        let empty = WindowPlotInput { map: "m".into(), groups: vec![] };
        assert!(render_svg(&empty).unwrap().contains("no windows or meetings"));
    }
}
