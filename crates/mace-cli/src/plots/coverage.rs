//! Fig. 4 of the paper for one map: global coverage (union of the robots' maps, top) and
//! shared coverage (intersection, bottom) over time, one line per strategy at the mean over
//! trials with a semi-transparent ±1 std band (clamped to 0–1), both said in a footnote on
//! the figure. The time axis starts at step 0 and ends where the picture stops changing:
//! the first sampled step from which on every mean curve stays within [`SETTLED_TOL`] of
//! its final value (a footnote gives that step and the last trial's), so one slow trial
//! does not squeeze every curve into the left half. The aggregation itself is
//! [`crate::stats::CoverageBand`]; a `progress.csv` with a step-0 row starts the curves at
//! 0, one without it (older runs) at the first sample.

use super::frame::{Area, Axis, Canvas, ChartFrame, Frame, text};
use super::{
    Figure, draw_err, seconds_per_step, step_tick_count, step_tick_label, strategy_colours,
};
use crate::stats::CoverageBand;
use plotters::prelude::*;

/// Suggested file stem: `coverage.png` / `coverage.svg` (add the map name when a run covers
/// several maps, e.g. `coverage_maze`).
pub const COVERAGE_STEM: &str = "coverage";

/// What Fig. 4 shows for one map.
#[derive(Debug, Clone, PartialEq)]
pub struct CoveragePlotInput {
    /// Map name, shown in the title (empty: no title).
    pub map: String,
    /// One band per strategy, in legend order.
    pub series: Vec<(String, CoverageBand)>,
    /// Seconds per step (the map's `step_duration_s`), shown with the axis unit; `None`
    /// leaves it out.
    pub step_s: Option<f64>,
}

const FOOTNOTE_PX: u32 = 52;

/// How close (coverage fraction) every mean curve must be to its final value for the time
/// axis to end: half a percentage point.
pub const SETTLED_TOL: f64 = 0.005;

/// The most points a line or band is drawn with, about one per 1.5 px of plot width. Trials
/// can run for tens of thousands of steps; more points than pixels makes the SVG large,
/// and plotters draws a thick polyline of sub-pixel segments with ragged edges.
const MAX_POINTS: usize = 560;

impl Figure for CoveragePlotInput {
    fn frame(&self) -> Frame {
        Frame::new((960, 900)).map_title("Coverage over time", &self.map).footnote(FOOTNOTE_PX)
    }

    fn draw<DB: DrawingBackend>(&self, canvas: &Canvas<DB>) -> anyhow::Result<()> {
        let (_, panels_h) = canvas.body.dim_in_pixel();
        let (upper, lower) = canvas.body.split_vertically(panels_h / 2);
        let colours = strategy_colours(self.series.iter().map(|(n, _)| n));
        let last_step = self.series.iter().filter_map(|(_, b)| b.steps.last()).max().copied();
        let end = settled_step(&self.series).unwrap_or(1).max(1);
        let x_desc = format!("time (steps{})", seconds_per_step(self.step_s));
        let axes = Axes { x_max: end as f64, x_desc: &x_desc };
        draw_panel(
            &upper,
            "Global coverage (known to any robot)",
            "global coverage",
            &axes,
            &self.series,
            &colours,
            |b| (&b.global_mean, &b.global_std),
        )?;
        draw_panel(
            &lower,
            "Shared coverage (known to every robot)",
            "shared coverage",
            &axes,
            &self.series,
            &colours,
            |b| (&b.shared_mean, &b.shared_std),
        )?;

        let mut notes = vec![
            "Lines: mean over trials (a trial that has ended keeps its final value). Bands: ±1 std."
                .to_string(),
        ];
        if let Some(last) = last_step.filter(|&l| l > end) {
            notes.push(format!(
                "The axis ends at step {end}: from there every mean curve stays within {} points \
                 of its final value (the last trial ended at step {last}).",
                100.0 * SETTLED_TOL
            ));
        }
        canvas.notes(&notes)
    }
}

/// The step where the time axis ends: the first sampled step from which on every mean
/// curve (global and shared, each strategy) stays within [`SETTLED_TOL`] of its final
/// value. `None` without samples.
fn settled_step(series: &[(String, CoverageBand)]) -> Option<u64> {
    let mut end = None;
    for (_, b) in series {
        for means in [&b.global_mean, &b.shared_mean] {
            let Some(&last) = means.last() else { continue };
            let k = means.iter().rposition(|m| (m - last).abs() > SETTLED_TOL).map_or(0, |i| i + 1);
            end = end.max(Some(b.steps[k]));
        }
    }
    end
}

/// What both panels share about the axes.
struct Axes<'a> {
    /// The last step shown.
    x_max: f64,
    /// The time axis' description.
    x_desc: &'a str,
}

/// Indices `0, k, 2k, …` plus the last index, at most about `max` of them.
fn sample_indices(len: usize, max: usize) -> Vec<usize> {
    if len == 0 {
        return Vec::new();
    }
    let stride = len.div_ceil(max.max(1)).max(1);
    let mut idx: Vec<usize> = (0..len).step_by(stride).collect();
    if idx.last() != Some(&(len - 1)) {
        idx.push(len - 1);
    }
    idx
}

#[allow(clippy::type_complexity)]
fn draw_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    caption: &str,
    y_desc: &str,
    axes: &Axes<'_>,
    series: &[(String, CoverageBand)],
    colours: &[RGBColor],
    pick: impl Fn(&CoverageBand) -> (&Vec<f64>, &Vec<f64>),
) -> anyhow::Result<()> {
    let x_ticks = step_tick_count(axes.x_max, 8);
    let mut chart = ChartFrame::new((4, 30, 6), (52, 70)).caption(caption).draw(
        area,
        Axis::new(0.0..axes.x_max, x_ticks, &step_tick_label).desc(axes.x_desc),
        // A little headroom so a curve at 1.0 is not hidden under the frame.
        Axis::new(0.0..1.02, 6, &|y: &f64| format!("{y:.1}")).desc(y_desc),
    )?;

    // Only the samples on the axis are drawn (the axis ends at a sampled step).
    let shown = |band: &CoverageBand| -> Vec<usize> {
        let n = band.steps.partition_point(|&s| s as f64 <= axes.x_max);
        sample_indices(n, MAX_POINTS)
    };
    // Bands first, so no band covers another strategy's line.
    for ((_, band), &colour) in series.iter().zip(colours) {
        let (mean, std) = pick(band);
        let idx = shown(band);
        let at =
            |i: usize, sign: f64| (band.steps[i] as f64, (mean[i] + sign * std[i]).clamp(0.0, 1.0));
        let mut outline: Vec<(f64, f64)> = idx.iter().map(|&i| at(i, 1.0)).collect();
        outline.extend(idx.iter().rev().map(|&i| at(i, -1.0)));
        if outline.len() >= 3 {
            chart
                .draw_series([Polygon::new(outline, colour.mix(0.18).filled())])
                .map_err(draw_err)?;
        }
    }
    for ((name, band), &colour) in series.iter().zip(colours) {
        let (mean, _) = pick(band);
        let idx = shown(band);
        let points = idx.iter().map(|&i| (band.steps[i] as f64, mean[i]));
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(3)))
            .map_err(draw_err)?
            .label(name.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 26, y)], colour.stroke_width(4))
            });
    }
    if !series.is_empty() {
        // Coverage curves rise from the lower left to the upper right, so the lower right
        // corner is the one place they never are.
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .margin(12)
            .label_font(text(18.0))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(120, 120, 120))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::{assert_title_band, render_rgb, render_svg, svg_texts};
    use super::*;

    /// A rising curve `1 − e^{−t/τ}` ending when it reaches 0.99, with a per-trial `τ`.
    fn trial(tau: f64, shared_lag: f64) -> Vec<(u64, f64, f64)> {
        let mut s = Vec::new();
        for t in 1..5000u64 {
            let g = 1.0 - (-(t as f64) / tau).exp();
            let sh = 1.0 - (-(t as f64) / (tau * shared_lag)).exp();
            s.push((t, g, sh));
            if sh >= 0.99 {
                break;
            }
        }
        s
    }

    pub(crate) fn sample(map: &str) -> CoveragePlotInput {
        let band = |taus: &[f64], lag: f64| {
            CoverageBand::from_trials(&taus.iter().map(|&t| trial(t, lag)).collect::<Vec<_>>())
        };
        CoveragePlotInput {
            map: map.to_string(),
            series: vec![
                ("MACE".into(), band(&[300.0, 340.0, 420.0], 1.3)),
                ("Rendezvous".into(), band(&[380.0, 420.0, 460.0], 1.1)),
                ("Opportunistic".into(), band(&[280.0, 360.0, 520.0], 1.6)),
            ],
            step_s: Some(1.0),
        }
    }

    #[test]
    fn sample_indices_keep_ends_and_bound_the_count() {
        assert_eq!(sample_indices(0, 10), Vec::<usize>::new());
        assert_eq!(sample_indices(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(sample_indices(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(sample_indices(11, 4), vec![0, 3, 6, 9, 10]);
        assert!(sample_indices(100_000, MAX_POINTS).len() <= MAX_POINTS + 1);
    }

    #[test]
    fn title_is_drawn_and_svg_names_panels_and_strategies() {
        assert_title_band(
            &render_rgb(&sample("tunnels")).unwrap(),
            &render_rgb(&sample("")).unwrap(),
        );
        let svg = render_svg(&sample("tunnels")).unwrap();
        for want in ["Coverage over time: tunnels", "Global coverage", "Shared coverage", "MACE"] {
            assert!(svg.contains(want), "missing {want}");
        }
        // Lines in the fixed strategy colours, bands as translucent polygons.
        assert!(svg.contains("#0072B2") || svg.contains("#0072b2"), "MACE blue");
        assert!(svg.contains("<polygon"));
    }

    #[test]
    fn the_axis_ends_where_the_curves_settle_and_says_so() {
        // Trial A reaches 1.0 at step 100; trial B creeps from 0.995 to 1.0 until step 1000,
        // so after step 100 both mean curves are within 0.0025 of their final values.
        let a: Vec<(u64, f64, f64)> =
            (0..=10).map(|k| (k * 10, k as f64 / 10.0, k as f64 / 10.0)).collect();
        let mut b = a.clone();
        b[10] = (100, 0.995, 0.995);
        b.extend((11..=100).map(|k| (k * 10, 0.995, 0.995)));
        b.push((1000, 1.0, 1.0));
        let band = CoverageBand::from_trials(&[a, b]);
        assert_eq!(band.steps[0], 0, "a step-0 row starts the curve at 0");
        let series = vec![("MACE".to_string(), band)];
        assert_eq!(settled_step(&series), Some(100));
        let input = CoveragePlotInput { map: "m".into(), series, step_s: Some(0.5) };
        let svg = render_svg(&input).unwrap();
        assert!(svg.contains("The axis ends at step 100"), "cut explained");
        assert!(svg.contains("the last trial ended at step 1000"));
        assert!(svg.contains("time (steps; 1 step = 0.5 s)"), "axis unit");
        assert!(svg.contains("Bands: ±1 std"), "band explained");
        // Without a step-0 row the curve starts at the first sample; nothing is invented.
        let late = CoverageBand::from_trials(&[vec![(10u64, 0.1, 0.1), (20, 1.0, 1.0)]]);
        assert_eq!(late.steps, vec![10, 20]);
    }

    #[test]
    fn a_one_step_trial_gets_whole_step_ticks() {
        let band = CoverageBand::from_trials(&[vec![(0u64, 0.5, 0.2), (1, 1.0, 1.0)]]);
        let input = CoveragePlotInput {
            map: "m".into(),
            series: vec![("MACE".into(), band)],
            step_s: None,
        };
        let svg = render_svg(&input).unwrap();
        // Ticks 0 and 1 once per panel on the time axis, nothing in between.
        let texts = svg_texts(&svg);
        let count = |t: &str| texts.iter().filter(|x| *x == t).count();
        assert_eq!((count("0"), count("1")), (2, 2), "{texts:?}");
    }

    #[test]
    fn empty_input_still_draws_axes() {
        let input = CoveragePlotInput { map: "empty".into(), series: vec![], step_s: None };
        let svg = render_svg(&input).unwrap();
        assert!(svg.contains("shared coverage"));
    }
}
