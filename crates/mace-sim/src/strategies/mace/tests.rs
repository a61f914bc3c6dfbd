//! Unit tests of MACE: the detour decision (taken, refused, the slack), the interrupt at
//! the step a window opens, dropped and missed windows, pair indices, and each variant's
//! mechanism against the paper's MACE in the same scenario.

use super::corridors::update_corridors;
use super::detour::plan;
use super::log::WindowLog;
use super::schedule::{before_plan, close_windows, is_open, on_contact};
use super::{Variants, is_forced, pair_index};
use crate::Trial;
use crate::config::{CorridorAnchor, FrontierConfig, SimConfig, WindowConfig};
use crate::robot::{Robot, Target, TargetKind};
use crate::strategies::Strategy;
use mace_core::formats::ascii;
use mace_core::grid::{Belief, Cell, TruthGrid};

/// A long room; robot 0 knows all of it but a pocket on the top row, whose edge is the
/// only frontier.
const ROOM: &str = "
    ################################################################################
    #..............................................................................#
    #..............................................................................#
    #..............................................................................#
    ################################################################################
";

fn scenario(truth: &TruthGrid, corridor: Vec<Cell>, budget_steps: u64) -> Option<Target> {
    scenario_with(truth, corridor, budget_steps, &Variants::PAPER, |_| ()).0
}

/// [`scenario`] with the variant mechanisms `var`, after `setup` changed robot 0; also
/// returns robot 0's window with robot 1 after planning.
fn scenario_with(
    truth: &TruthGrid,
    corridor: Vec<Cell>,
    budget_steps: u64,
    var: &Variants,
    setup: impl FnOnce(&mut Robot),
) -> (Option<Target>, crate::robot::PairWindow) {
    let cfg = SimConfig {
        team_size: 2,
        lidar_range_m: 3.0,
        frontier: FrontierConfig { min_cells: 1, ..FrontierConfig::default() },
        windows: WindowConfig {
            interval_steps: 100,
            lookahead_steps: 60,
            slack_steps: 5,
            ..WindowConfig::default()
        },
        ..SimConfig::default()
    };
    let mut trial =
        Trial::new("room", truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
    let (_, mut v) = trial.split();
    let r = &mut v.robots[0];
    let geom = *truth.geometry();
    let before = r.journal.len();
    for i in 0..geom.len() {
        let c = geom.cell(i);
        let pocket = c.y == 1 && (40..=44).contains(&c.x);
        if !pocket && r.belief.at(i) == Belief::Unknown {
            r.belief.set(i, truth.at(i).into());
            r.journal.push(i as u32);
        }
    }
    r.absorb_journal_tail(before, |_| ());
    r.windows[1].t_c = v.t + budget_steps;
    r.windows[1].corridor = corridor;
    r.clear_target();
    setup(r);
    let mut log = WindowLog::new(&cfg, truth.geometry());
    let target = plan(&mut v, &mut log, 0, var).map(|route| route.target());
    (target, v.robots[0].windows[1].clone())
}

fn partner_at(r: &mut Robot, at: Cell) {
    r.plans.set(1, mace_core::plans::Plan { stamp: 0, region: Some(at), frontier: Some(at) });
}

#[test]
fn partner_aware_pursuit_refuses_when_the_partner_cannot_make_it() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    let corridor = vec![Cell::new(48, 2), Cell::new(49, 2)];
    let partner = Variants { partner_aware: true, ..Variants::PAPER };
    // The partner's plan is 150 cells from the corridor: more than the 50-step budget
    // plus 5 of slack even in a straight line.
    let far = |r: &mut Robot| partner_at(r, Cell::new(200, 2));
    let (paper, _) = scenario_with(&truth, corridor.clone(), 50, &Variants::PAPER, far);
    assert_eq!(paper.unwrap().kind, TargetKind::Detour { teammate: 1 }, "the paper goes");
    let (t, w) = scenario_with(&truth, corridor.clone(), 50, &partner, far);
    assert_eq!(t.unwrap().kind, TargetKind::Frontier, "partner-aware explores on: {t:?}");
    assert!(!w.pursued);
    // A partner 12 cells away can make it: the detour is taken.
    let near = |r: &mut Robot| partner_at(r, Cell::new(60, 2));
    let (t, w) = scenario_with(&truth, corridor, 50, &partner, near);
    assert_eq!(t.unwrap().kind, TargetKind::Detour { teammate: 1 }, "{t:?}");
    assert!(w.pursued);
}

#[test]
fn the_cap_drops_a_long_mandatory_trip() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    // Forced (missed = missed_limit), corridor 68 cells away, Δc = 100: the paper goes
    // whatever the cost; a cap of 0.5 Δc = 50 steps drops it, a cap of 0.9 does not.
    let corridor = vec![Cell::new(78, 2), Cell::new(77, 3)];
    let forced = |r: &mut Robot| r.windows[1].missed = WindowConfig::default().missed_limit;
    let (paper, w) = scenario_with(&truth, corridor.clone(), 50, &Variants::PAPER, forced);
    assert_eq!(paper.unwrap().kind, TargetKind::CommPoint { teammate: 1 });
    assert!(w.pursued && !w.dropped);
    let cap = |f| Variants { cap_fraction: Some(f), ..Variants::PAPER };
    let (t, w) = scenario_with(&truth, corridor.clone(), 50, &cap(0.5), forced);
    assert_eq!(t.unwrap().kind, TargetKind::Frontier, "dropped: {t:?}");
    assert!(w.dropped && !w.pursued, "{w:?}");
    let (t, w) = scenario_with(&truth, corridor, 50, &cap(0.9), forced);
    assert_eq!(t.unwrap().kind, TargetKind::CommPoint { teammate: 1 }, "under the cap");
    assert!(!w.dropped);
}

/// Two robots in [`ROOM`] with a 3 m LiDAR, windows every 100 steps, lookahead 60.
fn two_in_the_room() -> SimConfig {
    SimConfig {
        team_size: 2,
        lidar_range_m: 3.0,
        windows: WindowConfig {
            interval_steps: 100,
            lookahead_steps: 60,
            ..WindowConfig::default()
        },
        ..SimConfig::default()
    }
}

#[test]
fn a_dropped_trip_is_missed_and_no_longer_interrupts() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    let cfg = two_in_the_room();
    let mut trial = Trial::new("room", &truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
    let (_, mut v) = trial.split();
    v.t = 10;
    for k in 0..2 {
        let w = &mut v.robots[k].windows[1 - k];
        w.t_c = 40;
        w.missed = cfg.windows.missed_limit;
        w.corridor = vec![Cell::new(78, 2)];
        w.dist_cells = 68.0;
        w.dist_step = 10;
    }
    v.robots[0].windows[1].dropped = true;
    v.robots[0].set_target(
        Target { cell: Cell::new(12, 2), kind: TargetKind::Frontier },
        &[Cell::new(10, 2), Cell::new(11, 2), Cell::new(12, 2)],
    );
    assert!(is_open(&v.robots[0], 1, v.t, v.p.speed_cells, &cfg), "forced and due to leave");
    before_plan(&mut v, 0);
    assert!(v.robots[0].target.is_some(), "a dropped trip does not interrupt");
    // It passes as missed at the end of its grace, and the next window is not dropped.
    let mut log = WindowLog::new(&cfg, truth.geometry());
    v.t = 40 + cfg.windows.forced_wait_steps + 1;
    assert!(!v.links.connected(0, 1), "a new trial has no links yet");
    close_windows(&mut v, &mut log);
    let w = &v.robots[0].windows[1];
    assert_eq!(w.missed, cfg.windows.missed_limit + 1, "missed");
    assert!(!w.dropped, "the next window starts afresh");
    assert_eq!(v.robots[1].windows[0].missed, w.missed);
}

#[test]
fn a_meeting_that_exchanges_nothing_stops_the_pursuit_until_something_is_learned() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    let cfg = two_in_the_room();
    let mut trial = Trial::new("room", &truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
    let (_, mut v) = trial.split();
    let mut log = WindowLog::new(&cfg, truth.geometry());
    let corridor = |v: &mut crate::view::TrialView<'_, '_>| {
        for k in 0..2 {
            let w = &mut v.robots[k].windows[1 - k];
            w.corridor = vec![Cell::new(78, 2)];
            w.missed = cfg.windows.missed_limit + 1;
        }
    };
    // The first meeting at an open window: nothing to compare with yet.
    v.t = 10;
    v.robots[0].windows[1].t_c = 40;
    v.robots[1].windows[0].t_c = 40;
    on_contact(&mut v, &mut log, &[0, 1], false, &Variants::PAPER);
    corridor(&mut v);
    assert!(!v.robots[0].windows[1].idle);
    assert!(is_forced(&v.robots[0], 1, &cfg));
    // The next, open again, with neither journal grown: nothing was exchanged, and neither
    // robot goes for the pair's window, mandatory or not.
    v.t = 60;
    on_contact(&mut v, &mut log, &[0, 1], false, &Variants::PAPER);
    corridor(&mut v);
    let t_c = v.robots[0].windows[1].t_c;
    v.t = t_c;
    for k in 0..2 {
        assert!(v.robots[k].windows[1 - k].idle, "robot {k}");
        assert!(!is_open(&v.robots[k], 1 - k, v.t, v.p.speed_cells, &cfg), "robot {k}");
    }
    // Robot 0 learns a cell: it goes again; robot 1, which learned nothing, still does not.
    let cell = (0..truth.geometry().len())
        .find(|&i| v.robots[0].belief.at(i) == Belief::Unknown)
        .unwrap();
    v.robots[0].belief.set(cell, truth.at(cell).into());
    v.robots[0].journal.push(cell as u32);
    assert!(is_open(&v.robots[0], 1, v.t, v.p.speed_cells, &cfg));
    assert!(!is_open(&v.robots[1], 0, v.t, v.p.speed_cells, &cfg));
    // A meeting after that exchanges the cell: not idle.
    on_contact(&mut v, &mut log, &[0, 1], false, &Variants::PAPER);
    assert!(!v.robots[0].windows[1].idle);
    assert!(!v.robots[1].windows[0].idle);
}

/// Robot 0 knowing the whole room, regions and plans set, the corridor of pair (0, 1)
/// after an encounter computed with `var`.
fn corridor_after_encounter(var: &Variants, frontiers: &[Cell]) -> Vec<Cell> {
    let truth = ascii::parse(ROOM).unwrap().truth;
    let cfg = SimConfig { team_size: 2, lidar_range_m: 3.0, ..SimConfig::default() };
    let mut trial = Trial::new("room", &truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
    let (_, mut v) = trial.split();
    let geom = *truth.geometry();
    let r = &mut v.robots[0];
    for i in 0..geom.len() {
        r.belief.set(i, truth.at(i).into());
    }
    // Robot 0 claims a region at x = 20, robot 1 one at x = 70; a heavy unclaimed region
    // at x = 35 goes to robot 0's cluster and pulls its centroid there.
    let region = |x, weight| mace_core::regions::Region {
        point: Cell::new(x, 2),
        weight,
        gain: 1.0,
        members: 1,
    };
    v.ws.regions = vec![region(20, 1), region(70, 1), region(35, 50)];
    for (k, x) in [(0, 20), (1, 70)] {
        let plan = mace_core::plans::Plan { stamp: 1, region: Some(Cell::new(x, 2)), frontier: None };
        v.robots[0].plans.set(k, plan);
    }
    v.ws.frontiers = frontiers
        .iter()
        .map(|&c| mace_core::frontier::Frontier { rep: c, size: 4, centroid: [f64::from(c.x), f64::from(c.y)] })
        .collect();
    update_corridors(&mut v, &[0, 1], var);
    let c = v.robots[0].windows[1].clone().corridor;
    assert_eq!(c, v.robots[1].windows[0].corridor, "both robots hold it");
    assert!(!c.is_empty());
    c
}

#[test]
fn region_anchors_put_the_corridor_where_the_robots_go() {
    let near = |c: &[Cell], x: i32| c.iter().any(|p| (p.x - x).abs() <= 3);
    let paper = corridor_after_encounter(&Variants::PAPER, &[]);
    assert!(!near(&paper, 20), "the centroid is pulled to x ≈ 35: {paper:?}");
    let anchored = Variants { anchor: CorridorAnchor::Region, ..Variants::PAPER };
    let c = corridor_after_encounter(&anchored, &[]);
    assert!(near(&c, 20) && near(&c, 70), "at the claimed regions: {c:?}");
}

#[test]
fn frontier_preference_puts_the_corridor_next_to_a_frontier() {
    let anchored = Variants { anchor: CorridorAnchor::Region, ..Variants::PAPER };
    let frontier = [Cell::new(60, 2)];
    let plain = corridor_after_encounter(&anchored, &frontier);
    assert!(plain.iter().any(|p| p.x < 40), "spans the two regions: {plain:?}");
    let preferring = Variants { frontier_weight: Some(2.0), ..anchored };
    let c = corridor_after_encounter(&preferring, &frontier);
    assert!(c.iter().all(|p| (p.x - 60).abs() <= 12), "by the frontier: {c:?}");
}


#[test]
fn a_cheap_detour_is_taken() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    // Frontier ~32 cells ahead, corridor 6 beyond it: 38 of a 50-step budget.
    let t = scenario(&truth, vec![Cell::new(48, 2), Cell::new(49, 2)], 50).unwrap();
    assert_eq!(t.kind, TargetKind::Detour { teammate: 1 }, "{t:?}");
    assert!((39..=45).contains(&t.cell.x), "the first waypoint is the frontier: {t:?}");
}

#[test]
fn an_expensive_detour_is_not_taken() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    // The corridor is 68 cells away: more than the 50-step budget plus 5 of slack.
    let t = scenario(&truth, vec![Cell::new(78, 2), Cell::new(77, 3)], 50).unwrap();
    assert_eq!(t.kind, TargetKind::Frontier, "{t:?}");
}

#[test]
fn a_late_but_reachable_corridor_uses_the_slack() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    // 20 cells away with 17 steps left and 5 of slack: straight to the corridor.
    let t = scenario(&truth, vec![Cell::new(30, 3)], 17).unwrap();
    assert_eq!(t.kind, TargetKind::CommPoint { teammate: 1 }, "{t:?}");
    assert_eq!(t.cell, Cell::new(30, 3));
}

/// A window is open for planning once `t + δ > t_c`, so the interrupt must fire at
/// `t + δ == t_c + 1` (not at `t + δ == t_c`, when it is not open yet): a robot on a default
/// target reconsiders at the step an unforced window opens, and only then.
#[test]
fn interrupt_fires_when_an_unforced_window_opens() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    let cfg = two_in_the_room();
    let delta = cfg.windows.lookahead_steps;
    let interrupted = |t_c_ahead: u64| {
        let mut trial =
            Trial::new("room", &truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
        let (_, mut v) = trial.split();
        v.t = 10;
        let r = &mut v.robots[0];
        r.set_target(
            Target { cell: Cell::new(12, 2), kind: TargetKind::Frontier },
            &[Cell::new(10, 2), Cell::new(11, 2), Cell::new(12, 2)],
        );
        let w = &mut r.windows[1];
        w.t_c = v.t + t_c_ahead;
        w.corridor = vec![Cell::new(60, 2)];
        assert!(!is_forced(&v.robots[0], 1, &cfg));
        let open = is_open(&v.robots[0], 1, v.t, v.p.speed_cells, &cfg);
        before_plan(&mut v, 0);
        (open, v.robots[0].target.is_none())
    };
    // At t the window is open once t + δ > t_c.
    assert_eq!(interrupted(delta - 1), (true, true), "the window opens now: reconsider");
    assert_eq!(interrupted(delta), (false, false), "not open yet");
    assert_eq!(interrupted(delta - 2), (true, false), "open since the last step: once only");
}

#[test]
fn pair_indices_are_distinct() {
    let n = 4;
    let mut seen = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            assert_eq!(pair_index(a, b, n), pair_index(b, a, n));
            seen.push(pair_index(a, b, n));
        }
    }
    assert_eq!(seen, (0..6).collect::<Vec<_>>());
}

#[test]
fn value_weighed_pursuit_declines_a_meeting_with_nothing_to_give() {
    let truth = ascii::parse(ROOM).unwrap().truth;
    let corridor = vec![Cell::new(48, 2), Cell::new(49, 2)];
    let value = Variants { value_ratio: Some(1.0), ..Variants::PAPER };
    // The cheap detour the paper's MACE takes (`a_cheap_detour_is_taken`), but robot 0 has
    // learned nothing since it last talked to robot 1: it explores instead.
    let (t, _) = scenario_with(&truth, corridor, 50, &value, |r| {
        r.windows[1].contact_journal = r.journal.len();
    });
    assert_eq!(t.map(|t| t.kind), Some(TargetKind::Frontier), "{t:?}");
}
