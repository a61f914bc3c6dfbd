//! The window records of MACE (paper Sec. IV-B): per pair the window now scheduled, and every
//! window that closed, with what each robot did for it (distance at opening, pursuit and the
//! reasons it did not pursue, arrival, waiting, travel). No decision reads them; they become
//! `windows.csv` through [`WindowRecord`].

use super::schedule::is_open;
use super::{is_forced, pair_index};
use crate::config::SimConfig;
use crate::robot::{Robot, TargetKind, Wait};
use crate::view::TrialView;
use crate::windows::{PendingWindow, WindowKind, WindowOutcome, WindowRecord};
use mace_core::distance_field::DistanceField;
use mace_core::grid::{Belief, GridGeometry};

/// How a window ends when the pair gets a new one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Closing {
    /// The pair communicated while it was open.
    Met,
    /// Its grace passed without contact.
    Missed,
    /// The pair met before it opened, on a changed map, neither robot having gone for it: it
    /// never came due and leaves no record.
    Replaced,
}

/// The record of every pair's current window and of the windows that closed. Its
/// measurements use their own distance field, so they cannot change a decision.
pub(super) struct WindowLog {
    /// Team size.
    n: usize,
    /// `δ`.
    lookahead_steps: u64,
    /// The grid (corridor centres in metres).
    geom: GridGeometry,
    /// Per pair, in [`pair_index`] order: its window now scheduled.
    pending: Vec<PendingWindow>,
    /// Windows that closed, in closing order.
    closed: Vec<WindowRecord>,
    /// Scratch field for the distance to a corridor when a window opens, allocated at the
    /// first opening.
    field: Option<DistanceField>,
}

impl WindowLog {
    /// The windows every pair starts with: `t_c = Δc`, no corridor yet.
    pub(super) fn new(cfg: &SimConfig, geom: &GridGeometry) -> Self {
        let n = cfg.team_size;
        let mut pending = Vec::with_capacity(n * n.saturating_sub(1) / 2);
        for a in 0..n {
            for b in a + 1..n {
                let forced = cfg.windows.missed_limit + pair_index(a, b, n) as u32 == 0;
                pending.push(PendingWindow::new(
                    WindowKind::Window,
                    [a, b],
                    0,
                    cfg.windows.interval_steps,
                    forced,
                    &[],
                    geom,
                ));
            }
        }
        Self {
            n,
            lookahead_steps: cfg.windows.lookahead_steps,
            geom: *geom,
            pending,
            closed: Vec::new(),
            field: None,
        }
    }

    /// The current window of the pair `(i, j)`.
    pub(super) fn window(&mut self, i: usize, j: usize) -> &mut PendingWindow {
        &mut self.pending[pair_index(i, j, self.n)]
    }

    /// The pair `(a, b)` has a new window, as robot `a` now holds it (scheduled at `t`);
    /// the one it replaces closes as `how`.
    pub(super) fn reschedule(
        &mut self,
        robots: &[Robot],
        a: usize,
        b: usize,
        t: u64,
        cfg: &SimConfig,
        how: Closing,
    ) {
        let w = &robots[a].windows[b];
        let next = PendingWindow::new(
            WindowKind::Window,
            [a.min(b), a.max(b)],
            t,
            w.t_c,
            is_forced(&robots[a], b, cfg),
            &w.corridor,
            &self.geom,
        );
        let old = std::mem::replace(self.window(a, b), next);
        match how {
            Closing::Met => self.closed.push(old.close_met(t)),
            Closing::Missed => self.closed.push(old.close(WindowOutcome::Missed, t)),
            Closing::Replaced => {}
        }
    }

    /// Phase 4: each robot's path distance to the corridor of every window that opens now
    /// (`t = t_c − δ`), on its own belief.
    pub(super) fn measure_openings(&mut self, v: &TrialView<'_, '_>) {
        let t = v.t;
        for a in 0..self.n {
            for b in a + 1..self.n {
                let k = pair_index(a, b, self.n);
                if t + self.lookahead_steps != self.pending[k].t_c() {
                    continue;
                }
                let corridor = &v.robots[a].windows[b].corridor;
                if corridor.is_empty() {
                    continue;
                }
                let field = self.field.get_or_insert_with(|| DistanceField::new(&self.geom));
                for r in [&v.robots[a], &v.robots[b]] {
                    let belief = &r.belief;
                    field.compute(|i| belief.at(i) == Belief::Free, &[r.pos], None);
                    let d = corridor.iter().map(|&c| field.cells_at(c)).fold(f64::INFINITY, f64::min);
                    self.pending[k].robot(r.id).dist_at_open_m =
                        d.is_finite().then(|| d * self.geom.resolution_m());
                }
            }
        }
    }

    /// After `before_plan`: a robot that keeps serving one window (on its way, or waiting)
    /// serves it instead of every other window open now.
    pub(super) fn note_serving(&mut self, v: &TrialView<'_, '_>, i: usize) {
        let r = &v.robots[i];
        let serving = match (r.wait, r.target.map(|x| x.kind)) {
            (Some(Wait { teammate: Some(k), .. }), _) => k,
            (None, Some(TargetKind::Detour { teammate } | TargetKind::CommPoint { teammate })) => {
                teammate
            }
            _ => return,
        };
        self.note_other_windows(v, i, serving);
    }

    /// Robot `i` serves its window with `serving`: every other window of `i` open now is
    /// served by another window.
    fn note_other_windows(&mut self, v: &TrialView<'_, '_>, i: usize, serving: usize) {
        let r = &v.robots[i];
        for j in 0..self.n {
            if j != i && j != serving && is_open(r, j, v.t, v.p.speed_cells, v.p.cfg) {
                self.window(i, j).reasons(i).other_window = true;
            }
        }
    }

    /// Phase 8: waiting and travel of every robot, to the window it served.
    pub(super) fn count_effort(&mut self, v: &TrialView<'_, '_>) {
        for i in 0..self.n {
            let a = v.activity[i];
            match (a.wait, a.target.map(|x| x.kind)) {
                (Some(Wait { teammate: Some(j), .. }), _) => {
                    self.window(i, j).robot(i).waited_steps += 1;
                }
                (None, Some(TargetKind::Detour { teammate: j } | TargetKind::CommPoint { teammate: j })) => {
                    let r = self.window(i, j).robot(i);
                    r.travel_steps += 1;
                    r.travel_new_cells += u64::from(a.new_cells);
                }
                _ => {}
            }
        }
    }

    /// The closed records and, closed as open at the end, the pending ones.
    pub(super) fn records(&self, end_step: u64) -> Vec<WindowRecord> {
        let mut out = self.closed.clone();
        out.extend(self.pending.iter().map(|p| p.clone().close(WindowOutcome::OpenAtEnd, end_step)));
        out
    }
}
