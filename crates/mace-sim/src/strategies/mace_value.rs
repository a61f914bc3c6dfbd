//! MACE with value-weighed pursuit: an unforced window is pursued only when the information the
//! robot expects the meeting to exchange is worth more than the robot-steps it costs.
//!
//! The paper's detour decision asks only whether the corridor can be reached within the budget;
//! a meeting between two robots that have little the other needs then costs a trip and a wait
//! for nothing. Other mechanisms follow `variants:`. See `docs/strategies.md` ("Variants of
//! MACE").
//!
//! Everything is counted in **cells** (one unit):
//! - *give*: the cells the robot learned since it last talked to the partner (its journal since
//!   then, which the partner cannot have from it) that lie within `exploration.region_radius_m`
//!   of where the partner's last known plan sends it (its frontier, else its region): what the
//!   partner is expected to need. Without a known plan every new cell counts.
//! - *get*: what the partner brings, which the robot cannot see; it is taken to be as large as
//!   *give* (both explored for the same time), so the meeting's value is `2 · give`.
//! - *cost*: the robot-steps of the trip to the corridor (its measured path distance over the
//!   speed) and of the wait (`windows.wait_steps`), for both robots, each valued at what the
//!   robot learned per step since the last contact (`ρ`): `2 · ρ · (trip + wait)`.
//!
//! The window is pursued when `give > 0` and `2 · give ≥ value_ratio · 2 · ρ · (trip + wait)`:
//! the share of what it learned that the partner needs is at least `value_ratio` times the
//! share of the time apart that the meeting costs. A mandatory rendezvous is always pursued, as
//! in the paper. A declined window says `not_worth` in `windows.csv`.
//!
//! This file holds the mechanism: [`Variants::value_weighed`] turns it on, and MACE's detour
//! decision (`mace/detour.rs`) asks [`not_worth_it`] before it plans for an unforced window.

use super::mace::{Mace, Variants};
use crate::config::VariantConfig;
use crate::robot::Robot;
use crate::strategy::StrategyInfo;
use mace_core::grid::GridGeometry;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-value",
    label: "MACE-value",
    description: "MACE, pursue a window only if what the meeting brings is worth its trip and wait (variants.value_weighing)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::value_weighed(&config.variants))),
};

impl Variants {
    /// [`Self::from_config`] with value-weighed pursuit.
    pub fn value_weighed(v: &VariantConfig) -> Self {
        Variants { value_ratio: Some(v.value_ratio), ..Self::from_config(v) }
    }
}

/// What a meeting of robot `r` with `j` is worth against what it costs, in cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Worth {
    /// `2 · give`: the cells the meeting is expected to exchange.
    pub value: f64,
    /// `2 · ρ · (trip + wait)`: the cells both robots would have learned in the steps the
    /// meeting costs.
    pub cost: f64,
}

/// The value and cost of the window of `r` with `j` at step `t`, the trip and the wait
/// taking `steps`; `radius_cells` is how near the partner's plan a cell must lie to count
/// as needed.
pub(super) fn worth(
    r: &Robot,
    j: usize,
    t: u64,
    steps: f64,
    radius_cells: f64,
    geom: &GridGeometry,
) -> Worth {
    let w = &r.windows[j];
    let since = w.contact_journal.min(r.journal.len());
    let new = &r.journal[since..];
    let near = r.plans.get(j).and_then(|p| p.frontier.or(p.region));
    let give = match near {
        Some(at) => {
            let r2 = radius_cells * radius_cells;
            new.iter()
                .filter(|&&k| {
                    let c = geom.cell(k as usize);
                    let (dx, dy) = (c.x as f64 - at.x as f64, c.y as f64 - at.y as f64);
                    dx * dx + dy * dy <= r2
                })
                .count()
        }
        None => new.len(),
    };
    let apart = t.saturating_sub(w.last_contact).max(1) as f64;
    let rho = new.len() as f64 / apart;
    Worth { value: 2.0 * give as f64, cost: 2.0 * rho * steps }
}

/// Whether the window is not worth pursuing at `ratio`: nothing the partner needs, or less
/// than `ratio` times the cost.
pub(super) fn not_worth_it(worth: Worth, ratio: f64) -> bool {
    worth.value <= 0.0 || worth.value < ratio * worth.cost
}

#[cfg(test)]
mod tests {
    use super::*;
    use mace_core::grid::Cell;
    use mace_core::plans::Plan;

    /// Robot 0 learned the 50 cells of row 0 west of x = 50 in the 100 steps since it last
    /// talked to robot 1, whose plan sends it to (10, 0): 11 of them lie within 5 cells.
    fn robot() -> (Robot, GridGeometry) {
        let geom = GridGeometry::new(100, 10, 1.0, [0.0, 0.0]).unwrap();
        let mut r = Robot::new(0, 2, Cell::new(0, 0), &geom, 100, 10.0, 1);
        r.journal.extend((0..50).map(|x| geom.idx(Cell::new(x, 0)) as u32));
        r.plans.set(1, Plan { stamp: 0, region: Some(Cell::new(10, 0)), frontier: None });
        (r, geom)
    }

    #[test]
    fn value_counts_what_the_partner_needs_and_cost_the_steps_at_the_robots_rate() {
        let (r, geom) = robot();
        // ρ = 50 / 100; trip 20 cells at 1 per step plus a 20-step wait: 40 steps.
        let w = worth(&r, 1, 100, 40.0, 5.0, &geom);
        assert_eq!(w, Worth { value: 22.0, cost: 40.0 });
        assert!(not_worth_it(w, 1.0));
        assert!(!not_worth_it(w, 0.5));
        // Without a plan for the partner every new cell counts.
        let mut r = r;
        r.plans = mace_core::plans::PlanTable::new(2);
        assert_eq!(worth(&r, 1, 100, 40.0, 5.0, &geom).value, 100.0);
    }

    #[test]
    fn nothing_learned_since_the_last_contact_is_never_worth_a_trip() {
        let (mut r, geom) = robot();
        r.windows[1].contact_journal = r.journal.len();
        let w = worth(&r, 1, 100, 0.0, 5.0, &geom);
        assert_eq!(w, Worth { value: 0.0, cost: 0.0 });
        assert!(not_worth_it(w, 1.0), "nothing to give");
    }
}
