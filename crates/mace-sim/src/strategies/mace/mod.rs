//! MACE (paper Sec. IV-B, IV-C, Algorithm 1; SPEC §5, §6): communication windows, corridors,
//! the orienteering detour decision, waiting, missed windows and mandatory rendezvous.
//!
//! Per pair `(i, j)` both robots keep `t_c_ij`, `missed_ij` and `C_ij`. They are set together
//! when the pair is in contact and advanced by the same rule when a window passes, so the two
//! copies never differ (a test checks this over whole trials):
//! - **contact** during an open window (`t ≥ t_c − δ`) closes it as successful; contact on a
//!   changed map (`Δm`) schedules a new window `t + Δc` and a new corridor;
//! - a window closes as **missed** when `t > t_c + grace` without contact (`grace` is the
//!   waiting time, longer for a mandatory rendezvous), and the next is `t + Δc`;
//! - once `missed ≥ missed_limit + offset_ij` the window is **mandatory**: both go to `C_ij`
//!   whatever the cost and wait longer. `offset_ij` is the pair's index, so no robot owes two
//!   mandatory meetings at the same miss count. After
//!   [`FORCED_ATTEMPTS`](schedule::FORCED_ATTEMPTS) failed mandatory meetings the pair drops
//!   its corridor until it next meets.
//!
//! When a robot needs a target and a window is within `δ` (`t > t_c − δ`), it takes the
//! teammate it has been out of contact with longest and solves the budgeted orienteering
//! problem from its position through frontiers to a sink of `C_ij` within `B = t_c − t`; the
//! route's first waypoint becomes its target, and it re-solves after each frontier (receding
//! horizon). A robot on a default-exploration target drops it once, at the step a window
//! opens, so that it reconsiders with the window in mind.
//!
//! This file holds the registry entry, the hooks and the [`Variants`] switches; each
//! mechanism of the paper has its own file:
//! - [`schedule`]: the windows themselves — contact, closing as missed, mandatory
//!   rendezvous, waiting, the lookahead that opens a window for planning (Sec. IV-B);
//! - [`corridors`]: where a pair's corridor `C_ij` lies, `updateCommPoints` (Algorithm 3);
//! - [`detour`]: planning, the orienteering detour decision (Sec. IV-C);
//! - [`log`]: the window records, which no decision reads.
//!
//! The variants' mechanisms live in the variants' own files next to their registry entries
//! (`mace_anchor.rs`, `mace_partner.rs`, `mace_frontier.rs`, `mace_cap.rs`, `mace_value.rs`,
//! and the combination `mace_adaptive.rs`); the core calls them where a [`Variants`] switch is on.

mod corridors;
mod detour;
mod log;
mod schedule;
#[cfg(test)]
mod tests;

use crate::config::{CorridorAnchor, SimConfig, VariantConfig};
use crate::robot::{Robot, Target, TargetKind};
use crate::strategy::{StrategyHooks, StrategyInfo};
use crate::view::{Contact, Route, TrialView};
use crate::windows::WindowRecord;
use log::WindowLog;
use mace_core::grid::GridGeometry;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace",
    label: "MACE",
    description: "communication windows, orienteering detours, waiting, mandatory rendezvous \
                  (the paper's MACE)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::new(config, geom)),
};

/// MACE's hooks. Its schedules are the robots' own (`Robot::windows`, `Robot::wait`); the
/// hooks keep the window records, which no decision reads, and the variant mechanisms the
/// trial uses. A variant of MACE in a sibling file can hold one and forward the hooks it
/// does not change, or build one [`Mace::with_variants`].
pub(super) struct Mace {
    log: WindowLog,
    var: Variants,
}

impl Mace {
    /// The hooks of one trial with `cfg` on a grid of `geom`, with the variant switches of
    /// `cfg.variants` (all off by default: the paper's MACE).
    pub(super) fn new(cfg: &SimConfig, geom: &GridGeometry) -> Self {
        Self::with_variants(cfg, geom, Variants::from_config(&cfg.variants))
    }

    /// The hooks of one trial using the mechanisms `var`.
    pub(super) fn with_variants(cfg: &SimConfig, geom: &GridGeometry, var: Variants) -> Self {
        Self { log: WindowLog::new(cfg, geom), var }
    }
}

/// The variant mechanisms of one MACE trial (`docs/strategies.md`); the tests'
/// `Variants::PAPER` has them all off. Each variant's file adds the constructor that turns
/// its mechanism on ([`Variants::anchored`] in `mace_anchor.rs`, and so on).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Variants {
    /// Corridor anchors: the paper's aggregate centroids, or the claimed regions.
    pub anchor: CorridorAnchor,
    /// Pursue an unforced window only when the partner's estimate fits too.
    pub partner_aware: bool,
    /// Productive meeting points: penalty per cell of distance to the nearest frontier.
    pub frontier_weight: Option<f64>,
    /// Drop a mandatory trip longer than this fraction of `Δc`.
    pub cap_fraction: Option<f64>,
    /// Pursue an unforced window only when its value reaches this multiple of its cost.
    pub value_ratio: Option<f64>,
}

impl Variants {
    /// The paper's MACE: no variant mechanism.
    #[cfg(test)]
    pub const PAPER: Variants = Variants {
        anchor: CorridorAnchor::Centroid,
        partner_aware: false,
        frontier_weight: None,
        cap_fraction: None,
        value_ratio: None,
    };

    /// The mechanisms `v` switches on, with its parameters.
    pub fn from_config(v: &VariantConfig) -> Self {
        Variants {
            anchor: v.anchor,
            partner_aware: v.partner_aware,
            frontier_weight: v.frontier_preference.then_some(v.frontier_weight),
            cap_fraction: v.cap_trips.then_some(v.cap_fraction),
            value_ratio: v.value_weighing.then_some(v.value_ratio),
        }
    }
}

impl StrategyHooks for Mace {
    fn on_contact(&mut self, v: &mut TrialView<'_, '_>, group: &[usize], contact: Contact) {
        schedule::on_contact(v, &mut self.log, group, contact.map_changed, &self.var);
    }

    fn after_contacts(&mut self, v: &mut TrialView<'_, '_>) {
        schedule::close_windows(v, &mut self.log);
        self.log.measure_openings(v);
    }

    fn before_plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) {
        schedule::before_plan(v, i);
        self.log.note_serving(v, i);
    }

    fn plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) -> Option<Route> {
        detour::plan(v, &mut self.log, i, &self.var)
    }

    fn on_arrival(&mut self, v: &mut TrialView<'_, '_>, i: usize, target: Target) {
        if let TargetKind::CommPoint { teammate } = target.kind {
            schedule::start_waiting(&mut v.robots[i], teammate, v.p.cfg);
            self.log.window(i, teammate).arrive(i, v.t);
        }
    }

    fn end_of_step(&mut self, v: &mut TrialView<'_, '_>) {
        self.log.count_effort(v);
    }

    fn window_records(&self, end_step: u64) -> Vec<WindowRecord> {
        self.log.records(end_step)
    }
}

/// Index of the pair `(a, b)` among all pairs of an `n`-robot team, in `(0,1), (0,2), …`
/// order: the pair's mandatory-rendezvous offset.
pub fn pair_index(a: usize, b: usize, n: usize) -> usize {
    let (a, b) = (a.min(b), a.max(b));
    a * n - a * (a + 1) / 2 + (b - a - 1)
}

/// Whether the window of `i` with `j` is a mandatory rendezvous.
pub fn is_forced(r: &Robot, j: usize, cfg: &SimConfig) -> bool {
    let n = r.windows.len();
    r.windows[j].missed >= cfg.windows.missed_limit + pair_index(r.id, j, n) as u32
}
