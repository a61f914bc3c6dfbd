//! The windows of MACE (paper Sec. IV-B, Algorithm 1; SPEC §5): what contact does to a pair's
//! window, when a window closes as missed and becomes a mandatory rendezvous, when it opens
//! for planning (the lookahead `δ`, or just in time for a far mandatory one), and waiting at
//! the corridor. Both robots of a pair apply these rules to equal copies of `t_c`, `missed`
//! and `C_ij`, so the copies stay equal.

use super::corridors::update_corridors;
use super::log::{Closing, WindowLog};
use super::{Variants, is_forced, pair_index};
use crate::config::SimConfig;
use crate::event::Event;
use crate::robot::{Robot, TargetKind, Wait};
use crate::view::TrialView;
use crate::workspace::Workspace;

/// The waiting time of the window of `r` with `j`: `forced_wait_steps` for a mandatory
/// rendezvous, `wait_steps` otherwise.
fn grace(r: &Robot, j: usize, cfg: &SimConfig) -> u64 {
    if is_forced(r, j, cfg) { cfg.windows.forced_wait_steps } else { cfg.windows.wait_steps }
}

/// Mandatory rendezvous that may fail in a row before a pair gives its corridor up until it
/// next meets (a corridor one robot cannot reach would otherwise hold both forever).
pub const FORCED_ATTEMPTS: u32 = 3;

/// Drops a target or wait that served the window with `j`.
fn release(r: &mut Robot, j: usize) {
    if r.wait.is_some_and(|w| w.teammate == Some(j)) {
        r.wait = None;
    }
    if let Some(t) = r.target
        && matches!(t.kind, TargetKind::Detour { teammate } | TargetKind::CommPoint { teammate } if teammate == j)
    {
        r.clear_target();
    }
}

/// Phase 3 for MACE: subteam `group` is in contact at step `t`.
pub(super) fn on_contact(
    v: &mut TrialView<'_, '_>,
    log: &mut WindowLog,
    group: &[usize],
    map_changed: bool,
    var: &Variants,
) {
    let t = v.t;
    let cfg = v.p.cfg;
    let mut rescheduled = Vec::new();
    for (ia, &a) in group.iter().enumerate() {
        for &b in &group[ia + 1..] {
            let w = &v.robots[a].windows[b];
            let open = t + cfg.windows.lookahead_steps >= w.t_c;
            // A pair that went for its window (a mandatory rendezvous departs before the
            // window opens) and meets on the way on a changed map met for that window: it
            // is rescheduled like any meeting, and recorded and counted as one.
            let pursued = w.pursued || v.robots[b].windows[a].pursued;
            let open = open || (map_changed && pursued);
            if open {
                v.comm.windows_scheduled += 1;
                v.comm.windows_successful += 1;
                v.events.push(Event::WindowSuccess { a, b });
            }
            if open || map_changed {
                // Nothing new: both journals are as long as right after the pair's last
                // meeting, so neither learned anything since and this exchange gave nothing.
                let idle = open
                    && [(a, b), (b, a)].iter().all(|&(me, other)| {
                        v.robots[me].windows[other].met_journal
                            == Some(v.robots[me].journal.len())
                    });
                for (me, other) in [(a, b), (b, a)] {
                    let r = &mut v.robots[me];
                    let w = &mut r.windows[other];
                    if open && (w.reached || w.pursued) {
                        v.comm.windows_attended += 1;
                        r.stats.windows_attended += 1;
                    }
                    w.t_c = t + cfg.windows.interval_steps;
                    w.missed = 0;
                    w.pursued = false;
                    w.reached = false;
                    w.dropped = false;
                    w.met_journal = Some(r.journal.len());
                    w.idle = idle;
                    release(r, other);
                }
                rescheduled.push((a, b, open));
            }
        }
    }
    if map_changed {
        update_corridors(v, group, var);
    }
    for (a, b, open) in rescheduled {
        if open && log.window(a, b).forced() {
            v.comm.forced_rendezvous += 1;
        }
        let how = if open { Closing::Met } else { Closing::Replaced };
        log.reschedule(v.robots, a, b, t, cfg, how);
    }
}

/// Phase 4 for MACE: windows that passed without contact are missed. Both robots of a pair
/// apply the same rule to the same values; events are counted once per pair.
pub(super) fn close_windows(v: &mut TrialView<'_, '_>, log: &mut WindowLog) {
    let t = v.t;
    let cfg = v.p.cfg;
    let n = v.robots.len();
    for i in 0..n {
        for j in 0..n {
            if i == j || v.links.connected(i, j) {
                continue;
            }
            let g = grace(&v.robots[i], j, cfg);
            let r = &mut v.robots[i];
            let w = &mut r.windows[j];
            if t <= w.t_c + g {
                continue;
            }
            if w.reached {
                v.comm.windows_attended += 1;
                r.stats.windows_attended += 1;
            }
            w.missed += 1;
            w.t_c = t + cfg.windows.interval_steps;
            w.pursued = false;
            w.reached = false;
            w.dropped = false;
            let missed = w.missed;
            if missed >= cfg.windows.missed_limit + pair_index(i, j, n) as u32 + FORCED_ATTEMPTS {
                w.corridor.clear();
            }
            release(r, j);
            if i < j {
                v.comm.windows_scheduled += 1;
                v.comm.windows_missed += 1;
                v.events.push(Event::WindowMissed { a: i, b: j, missed });
                if missed == cfg.windows.missed_limit + pair_index(i, j, n) as u32 {
                    v.events.push(Event::ForcedRendezvous { a: i, b: j });
                }
                if log.window(i, j).forced() {
                    v.comm.forced_rendezvous += 1;
                }
                log.reschedule(v.robots, i, j, t, cfg, Closing::Missed);
            }
        }
    }
}

/// Steps of margin a mandatory rendezvous keeps when it departs just in time.
const DEPARTURE_MARGIN_STEPS: f64 = 2.0;

/// Whether the window with `j` is open for planning at `t`: within the lookahead,
/// `t > t_c − δ` (Algorithm 1), or, for a mandatory rendezvous, when the corridor is so far
/// that the robot must leave now to be there by `t_c` (its last measured distance plus what
/// it may have driven since).
///
/// Never while the window is *idle* for the robot: the pair's last meeting exchanged nothing
/// and the robot has learned nothing since (`PairWindow::idle`). This is what guarantees
/// progress: without new cells, exchanges end once every map in reach is equal, meetings
/// then exchange nothing, and a robot only goes for a window again after it has sensed or
/// received something — so it explores in between, mandatory rendezvous included.
pub(super) fn is_open(r: &Robot, j: usize, t: u64, speed_cells: f64, cfg: &SimConfig) -> bool {
    let w = &r.windows[j];
    if w.corridor.is_empty() || is_idle(r, j) {
        return false;
    }
    if within_lookahead(w.t_c, t, cfg) {
        return true;
    }
    is_forced(r, j, cfg) && {
        let bound = w.dist_cells + (t - w.dist_step) as f64 * speed_cells;
        t as f64 + bound / speed_cells + DEPARTURE_MARGIN_STEPS >= w.t_c as f64
    }
}

/// Whether the window of `r` with `j` is idle: the last meeting exchanged nothing new and
/// `r` has learned nothing since.
pub(super) fn is_idle(r: &Robot, j: usize) -> bool {
    let w = &r.windows[j];
    w.idle && w.met_journal == Some(r.journal.len())
}

/// `t > t_c − δ`: the window at `t_c` is within the lookahead at `t`.
fn within_lookahead(t_c: u64, t: u64, cfg: &SimConfig) -> bool {
    t + cfg.windows.lookahead_steps > t_c
}

/// `t = t_c − δ + 1`: the first step of [`within_lookahead`], the one step at which an
/// unforced window opens for planning.
fn opens_now(t_c: u64, t: u64, cfg: &SimConfig) -> bool {
    t + cfg.windows.lookahead_steps == t_c + 1
}

/// Before planning: a window that opens now (or a mandatory one that must be left for now)
/// interrupts a default target, so the robot reconsiders once with the window in mind; an
/// expired wait ends.
pub(super) fn before_plan(v: &mut TrialView<'_, '_>, i: usize) {
    let t = v.t;
    let cfg = v.p.cfg;
    let speed = v.p.speed_cells;
    let r = &mut v.robots[i];
    if r.wait.is_some_and(|w| w.until < t) {
        r.wait = None;
    }
    if r.target.is_some_and(|x| x.kind == TargetKind::Frontier) {
        let interrupt = (0..r.windows.len()).any(|j| {
            let w = &r.windows[j];
            j != i
                && !w.pursued
                && !w.dropped
                && (opens_now(w.t_c, t, cfg) || is_forced(r, j, cfg))
                && is_open(r, j, t, speed, cfg)
        });
        if interrupt {
            r.clear_target();
        }
    }
}

/// A robot reached a point of `C_ij`: it waits for `j` until the window's grace ends.
pub(super) fn start_waiting(r: &mut Robot, j: usize, cfg: &SimConfig) {
    let until = r.windows[j].t_c + grace(r, j, cfg);
    r.windows[j].reached = true;
    r.wait = Some(Wait { teammate: Some(j), until });
}

/// Records the robot's distance to each corridor from the field just computed, for the
/// just-in-time departure of mandatory rendezvous.
pub(super) fn measure_corridors(r: &mut Robot, ws: &Workspace, t: u64) {
    for w in &mut r.windows {
        if !w.corridor.is_empty() {
            w.dist_cells = w
                .corridor
                .iter()
                .map(|&c| ws.robot_field.cells_at(c))
                .fold(f64::INFINITY, f64::min);
            w.dist_step = t;
        }
    }
}
