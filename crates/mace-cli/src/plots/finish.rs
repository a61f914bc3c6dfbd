//! Fig. 3 of the paper for one map: the exploration finish step of each strategy as a
//! marker at the mean with min–max whiskers, in two panels — all trials (top) and the worst
//! 25% of trials (bottom; whiskers from the smallest step inside the worst group to the
//! overall maximum). The footnote says so on the figure; the value next to each marker is
//! rounded like the tables ([`crate::stats::fmt_steps`]).

use super::frame::{Area, Axis, Canvas, ChartFrame, Frame, draw_empty_note, text, text_nudge_px};
use super::{
    Figure, Target, draw_err, seconds_per_step, step_tick_count, step_tick_label, strategy_colours,
};
use crate::stats::{FinishStats, fmt_steps};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Suggested file stem: `finish_steps.png` / `finish_steps.svg` (add the map name when a
/// run covers several maps, e.g. `finish_steps_maze`).
pub const FINISH_STEM: &str = "finish_steps";

/// What Fig. 3 shows for one map.
#[derive(Debug, Clone, PartialEq)]
pub struct FinishPlotInput {
    /// Map name, shown in the title (empty: no title).
    pub map: String,
    /// One entry per strategy, in the order they appear on the x axis.
    pub strategies: Vec<(String, FinishStats)>,
    /// Seconds per step (the map's `step_duration_s`), shown with the axis unit; `None`
    /// leaves it out.
    pub step_s: Option<f64>,
}

const FOOTNOTE_PX: u32 = 52;

impl Figure for FinishPlotInput {
    fn frame(&self) -> Frame {
        let k = self.strategies.len() as u32;
        Frame::new((560 + 130 * k.max(1), 900))
            .map_title("Exploration finish time", &self.map)
            .footnote(FOOTNOTE_PX)
    }

    fn draw<DB: DrawingBackend>(&self, canvas: &Canvas<DB>) -> anyhow::Result<()> {
        let (_, panels_h) = canvas.body.dim_in_pixel();
        let (upper, lower) = canvas.body.split_vertically(panels_h / 2);

        let names: Vec<String> = self
            .strategies
            .iter()
            .map(|(name, s)| if s.n_finished < s.n { format!("{name}*") } else { name.clone() })
            .collect();
        let colours = strategy_colours(self.strategies.iter().map(|(n, _)| n));
        let all: Vec<Whisker> = self
            .strategies
            .iter()
            .map(|(_, s)| Whisker { mean: s.mean, lo: s.min, hi: s.max })
            .collect();
        let worst: Vec<Whisker> = self
            .strategies
            .iter()
            .map(|(_, s)| Whisker { mean: s.worst25_mean, lo: s.worst25_min, hi: s.max })
            .collect();
        let y_desc = format!("finish time (steps{})", seconds_per_step(self.step_s));
        let all_caption = panel_caption("All trials", self, |s| s.n);
        draw_panel(&upper, canvas.target, &all_caption, &y_desc, &names, &colours, &all)?;
        let worst_caption = panel_caption("Worst 25% of trials", self, |s| s.worst25_n);
        draw_panel(&lower, canvas.target, &worst_caption, &y_desc, &names, &colours, &worst)?;

        let mut notes = vec![
            "Marker and value: mean. Whiskers: min to max (top); lowest to highest of the worst 25% (bottom).",
        ];
        if self.strategies.iter().any(|(_, s)| s.n_finished < s.n) {
            notes.push("* includes trials that did not finish, counted at their last step");
        }
        canvas.notes(&notes)
    }
}

/// `"All trials (n = 20)"` when every strategy has the same count, else just the caption
/// (the counts then differ and a single `n` would be wrong).
fn panel_caption(base: &str, input: &FinishPlotInput, n: impl Fn(&FinishStats) -> usize) -> String {
    let mut counts = input.strategies.iter().map(|(_, s)| n(s));
    match counts.next() {
        Some(first) if counts.all(|c| c == first) => format!("{base} (n = {first})"),
        _ => base.to_string(),
    }
}

/// One strategy's marker and whisker ends, in steps.
#[derive(Debug, Clone, Copy)]
struct Whisker {
    mean: f64,
    lo: f64,
    hi: f64,
}

fn draw_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    target: Target,
    caption: &str,
    y_desc: &str,
    names: &[String],
    colours: &[RGBColor],
    values: &[Whisker],
) -> anyhow::Result<()> {
    let k = values.len();
    let finite = values.iter().flat_map(|v| [v.lo, v.hi, v.mean]).filter(|v| v.is_finite());
    let (lo, hi) =
        finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (y0, y1) = if lo.is_finite() {
        // Room above and below so the caps and value labels are not cut by the frame; the
        // axis need not start at 0 (differences of a few percent would vanish).
        let pad = ((hi - lo) * 0.12).max(hi.abs() * 0.02).max(1.0);
        ((lo - pad).max(0.0), hi + pad)
    } else {
        (0.0, 1.0)
    };
    let x_range = -0.5..(k.max(1) as f64 - 0.5);
    // Strategy names sit under integer positions; plotters asks for labels at "nice" points,
    // which for a range of `k` units and at most `k + 1` labels are exactly the integers.
    let label_for = |x: &f64| {
        let i = x.round();
        if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len() {
            names[i as usize].clone()
        } else {
            String::new()
        }
    };
    let frame = ChartFrame::new((4, 28, 4), (42, 76)).caption(caption).grid(200).categories();
    let mut chart = frame.draw(
        area,
        Axis::new(x_range, k + 1, &label_for),
        Axis::new(y0..y1, step_tick_count(y1 - y0, 6), &step_tick_label).desc(y_desc),
    )?;

    if k == 0 {
        return draw_empty_note(&mut chart, "no trials", (0.0, (y0 + y1) / 2.0));
    }
    for (i, (v, &colour)) in values.iter().zip(colours).enumerate() {
        if !v.mean.is_finite() {
            continue;
        }
        let x = i as f64;
        let stroke = colour.stroke_width(3);
        let cap = 0.12;
        chart
            .draw_series([
                PathElement::new(vec![(x, v.lo), (x, v.hi)], stroke),
                PathElement::new(vec![(x - cap, v.lo), (x + cap, v.lo)], stroke),
                PathElement::new(vec![(x - cap, v.hi), (x + cap, v.hi)], stroke),
            ])
            .map_err(draw_err)?;
        chart.draw_series([Circle::new((x, v.mean), 8, colour.filled())]).map_err(draw_err)?;
        // The value sits right of the whisker caps, so it never runs into one (with a
        // single worst trial the whisker collapses to a cap through the marker).
        let cap_px =
            chart.backend_coord(&(x + cap, v.mean)).0 - chart.backend_coord(&(x, v.mean)).0;
        let style = text(16.0).pos(Pos::new(HPos::Left, VPos::Center));
        let offset = (cap_px + 8, text_nudge_px(target, 16.0, VPos::Center));
        let label = EmptyElement::at((x, v.mean)) + Text::new(fmt_steps(v.mean), offset, style);
        chart.draw_series([label]).map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::{assert_title_band, render_rgb, render_svg, svg_texts};
    use super::*;

    pub(crate) fn sample(map: &str) -> FinishPlotInput {
        let stats = |v: &[f64]| FinishStats::from_steps(v).unwrap();
        FinishPlotInput {
            map: map.to_string(),
            strategies: vec![
                ("MACE".into(), stats(&[2900.0, 3100.0, 3050.0, 3400.0])),
                ("Rendezvous".into(), stats(&[3300.0, 3500.0, 3650.0, 3900.0])),
                ("Opportunistic".into(), stats(&[2800.0, 3200.0, 3300.0, 4300.0])),
            ],
            step_s: Some(1.0),
        }
    }

    #[test]
    fn title_text_is_drawn_into_the_png() {
        // The panel captions and axis labels are text too: the body must differ between a
        // plot and itself only where the title is.
        assert_title_band(&render_rgb(&sample("maze")).unwrap(), &render_rgb(&sample("")).unwrap());
    }

    #[test]
    fn svg_has_title_and_every_strategy_label() {
        let svg = render_svg(&sample("maze")).unwrap();
        for want in ["Exploration finish time: maze", "MACE", "Rendezvous", "Opportunistic"] {
            assert!(svg.contains(want), "missing {want}");
        }
        assert!(svg.contains("font-family=\"sans-serif\""));
        assert!(svg.contains("All trials (n = 4)") && svg.contains("Worst 25% of trials (n = 1)"));
        assert!(svg.contains("Whiskers: min to max"), "whiskers explained");
        assert!(svg.contains("finish time (steps; 1 step = 1 s)"), "axis unit");
        // Means 3112.5, 3587.5 and 3400 show as whole steps, as in the tables.
        let texts = svg_texts(&svg);
        assert!(texts.iter().any(|t| t == "3112"), "rounded mean label: {texts:?}");
    }

    #[test]
    fn a_one_step_trial_gets_whole_step_ticks() {
        let one = FinishStats::from_steps(&[1.0]).unwrap();
        let input = FinishPlotInput {
            map: "tiny".into(),
            strategies: vec![("MACE".into(), one)],
            step_s: None,
        };
        let svg = render_svg(&input).unwrap();
        // The axis spans 0..2 and plotters puts ticks at 0, 0.5, 1, 1.5, 2; formatted as
        // whole numbers those read `0 0 1 2 2`. Only the whole ones are labelled now: 0 and
        // 2 once per panel, 1 once per panel plus the mean's label.
        let texts = svg_texts(&svg);
        let count = |t: &str| texts.iter().filter(|x| *x == t).count();
        assert_eq!((count("0"), count("1"), count("2")), (2, 4, 2), "{texts:?}");
    }

    #[test]
    fn unfinished_trials_get_a_footnote_and_empty_input_draws() {
        let mut input = sample("maze");
        input.strategies[2].1 = FinishStats::from_trials(&[(100.0, true), (400.0, false)]).unwrap();
        let svg = render_svg(&input).unwrap();
        assert!(svg.contains("Opportunistic*") && svg.contains("did not finish"));
        let empty = FinishPlotInput { map: "maze".into(), strategies: vec![], step_s: None };
        assert!(render_svg(&empty).unwrap().contains("no trials"));
    }
}
