//! Window records: what each MACE communication window and each Rendezvous meeting of a
//! trial did — who was how far from the corridor when it opened, who went for it and who
//! did not and why, who arrived and waited, how it ended. The CLI writes them to
//! `windows.csv`, one row per record; the summary counters of a trial are counts over them
//! (see `metrics::CommStats`).
//!
//! Strategies fill a `PendingWindow` while a window is scheduled and turn it into a
//! [`WindowRecord`] when it closes. Nothing here is read by a decision: the records are
//! measurements only.

use mace_core::grid::{Cell, GridGeometry};

/// What a record is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum WindowKind {
    /// A MACE window of one pair.
    Window,
    /// A Rendezvous meeting of the whole team.
    Meeting,
}

/// Why a robot did not go for a window (the first that applies, in this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum WhyNot {
    /// The pair had no corridor, so the window never opened for planning.
    NoCorridor,
    /// The pair's last meeting exchanged nothing and the robot had learned nothing since,
    /// so it explored instead (MACE's progress rule).
    NothingNew,
    /// `mace-value`: the meeting was not worth its trip and wait (what the robot learned
    /// that the partner needs, against what both would learn in those steps).
    NotWorth,
    /// It planned while the window was open and the detour test found no route to the
    /// corridor within the budget plus the slack.
    NoRoute,
    /// While the window was open it planned a route for, travelled to, or waited for
    /// another teammate's window.
    OtherWindow,
    /// It never planned while the window was open (it kept a default-exploration target);
    /// for a meeting: it had not yet left for the meeting point when the meeting closed.
    NotReplanning,
}

/// How a window or meeting ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum WindowOutcome {
    /// Window: the pair communicated while it was open, both robots having gone for it.
    MetBothPursuing,
    /// Window: the pair communicated, one robot having gone for it.
    MetOnePursuing,
    /// Window: the pair communicated while neither had gone for it.
    MetByChance,
    /// Window: it closed without contact (its grace ended).
    Missed,
    /// Meeting: the whole team was in communication.
    Met,
    /// Meeting: the timeout passed first; the meeting was moved later.
    TimedOut,
    /// Still scheduled when the trial ended.
    OpenAtEnd,
}

/// Every outcome's and reason's name as written in `windows.csv`.
macro_rules! names {
    ($ty:ident { $($variant:ident => $name:literal),* $(,)? }) => {
        impl $ty {
            /// The name used in files.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),* }
            }

            /// The value called `name` in files.
            pub fn from_name(name: &str) -> Option<Self> {
                match name { $($name => Some($ty::$variant),)* _ => None }
            }
        }
    };
}

names!(WindowKind { Window => "window", Meeting => "meeting" });
names!(WhyNot {
    NoCorridor => "no_corridor",
    NothingNew => "nothing_new",
    NotWorth => "not_worth",
    NoRoute => "no_route",
    OtherWindow => "other_window",
    NotReplanning => "not_replanning",
});
names!(WindowOutcome {
    MetBothPursuing => "met_both_pursuing",
    MetOnePursuing => "met_one_pursuing",
    MetByChance => "met_by_chance",
    Missed => "missed",
    Met => "met",
    TimedOut => "timed_out",
    OpenAtEnd => "open_at_end",
});

impl WindowOutcome {
    /// Whether the window or meeting came due: it met or it was missed / timed out (not
    /// [`WindowOutcome::OpenAtEnd`]).
    pub fn came_due(self) -> bool {
        self != WindowOutcome::OpenAtEnd
    }

    /// Whether the robots communicated: a met window (any number pursuing) or meeting.
    pub fn met(self) -> bool {
        matches!(
            self,
            WindowOutcome::MetBothPursuing
                | WindowOutcome::MetOnePursuing
                | WindowOutcome::MetByChance
                | WindowOutcome::Met
        )
    }
}

/// One robot's part in a window or meeting.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotWindow {
    /// The robot.
    pub robot: usize,
    /// Path distance on its own belief to the nearest corridor cell (meeting: the meeting
    /// point) when the window opened (`t_c − δ`), metres; `None` when unreachable, when
    /// there was no corridor, or when the window closed before it opened.
    pub dist_at_open_m: Option<f64>,
    /// Whether it went for it: a detour, a slack route or a forced trip to the corridor
    /// (meeting: it left for the meeting point).
    pub pursued: bool,
    /// Why not, when it did not.
    pub why_not: Option<WhyNot>,
    /// Step it reached the corridor or meeting point, or its teammates, while pursuing.
    pub arrived_step: Option<u64>,
    /// Steps it waited at the corridor or meeting point for this window.
    pub waited_steps: u64,
    /// Robot-steps spent heading for this window (detour and corridor trip, or the return
    /// to the meeting point), waiting excluded.
    pub travel_steps: u64,
    /// Cells new to its belief sensed on those travel steps.
    pub travel_new_cells: u64,
}

/// One MACE window of a pair, or one Rendezvous meeting of the team.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowRecord {
    /// Window or meeting.
    pub kind: WindowKind,
    /// The robots, ascending ids (the pair, or the whole team).
    pub robots: Vec<RobotWindow>,
    /// Step at which it was scheduled (the encounter, the miss or timeout that moved it).
    pub scheduled_step: u64,
    /// The window's step `t_c` (meeting: the meeting step).
    pub t_c: u64,
    /// A mandatory rendezvous (MACE); always `false` for meetings.
    pub forced: bool,
    /// Cells of the corridor `C_ij` (meeting: 1, the point); 0 without one.
    pub corridor_cells: usize,
    /// Centre of the corridor cells in world metres (y up); `None` without a corridor.
    pub corridor_center_m: Option<[f64; 2]>,
    /// How it ended.
    pub outcome: WindowOutcome,
    /// Step it closed (contact, miss, timeout), or the trial's step count for
    /// [`WindowOutcome::OpenAtEnd`].
    pub closed_step: u64,
}

impl WindowRecord {
    /// The robot ids, ascending.
    pub fn robot_ids(&self) -> impl Iterator<Item = usize> + '_ {
        self.robots.iter().map(|r| r.robot)
    }

    /// Robots that pursued it.
    pub fn pursuing(&self) -> usize {
        self.robots.iter().filter(|r| r.pursued).count()
    }

    /// Sorts records into canonical order: by closing step, then by robots.
    pub fn sort(records: &mut [WindowRecord]) {
        records.sort_by(|a, b| {
            a.closed_step.cmp(&b.closed_step).then_with(|| a.robot_ids().cmp(b.robot_ids()))
        });
    }
}

/// What a robot did while a window was scheduled that only its reason for not pursuing
/// needs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Reasons {
    /// The detour test ran for this window and found no route.
    pub no_route: bool,
    /// The value-weighed pursuit (`mace-value`) found the meeting not worth its trip and
    /// wait.
    pub not_worth: bool,
    /// It served another window while this one was open.
    pub other_window: bool,
    /// The pair's last meeting exchanged nothing and the robot had learned nothing since,
    /// so it did not go (MACE's progress rule).
    pub nothing_new: bool,
}

/// A window or meeting being recorded while it is scheduled.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PendingWindow {
    record: WindowRecord,
    reasons: Vec<Reasons>,
}

impl PendingWindow {
    /// A window of `robots` (ascending) scheduled at `scheduled_step` for `t_c`, with its
    /// corridor (cells of `geom`).
    pub fn new(
        kind: WindowKind,
        robots: impl IntoIterator<Item = usize>,
        scheduled_step: u64,
        t_c: u64,
        forced: bool,
        corridor: &[Cell],
        geom: &GridGeometry,
    ) -> Self {
        let robots: Vec<RobotWindow> = robots
            .into_iter()
            .map(|robot| RobotWindow {
                robot,
                dist_at_open_m: None,
                pursued: false,
                why_not: None,
                arrived_step: None,
                waited_steps: 0,
                travel_steps: 0,
                travel_new_cells: 0,
            })
            .collect();
        let corridor_center_m = (!corridor.is_empty()).then(|| {
            let n = corridor.len() as f64;
            let sum = corridor.iter().fold([0.0, 0.0], |s, &c| {
                let p = geom.cell_center_m(c);
                [s[0] + p[0], s[1] + p[1]]
            });
            [sum[0] / n, sum[1] / n]
        });
        Self {
            reasons: vec![Reasons::default(); robots.len()],
            record: WindowRecord {
                kind,
                robots,
                scheduled_step,
                t_c,
                forced,
                corridor_cells: corridor.len(),
                corridor_center_m,
                outcome: WindowOutcome::OpenAtEnd,
                closed_step: scheduled_step,
            },
        }
    }

    /// The window's `t_c`.
    pub fn t_c(&self) -> u64 {
        self.record.t_c
    }

    /// Whether it is a mandatory rendezvous.
    pub fn forced(&self) -> bool {
        self.record.forced
    }

    fn slot(&self, robot: usize) -> usize {
        self.record
            .robots
            .iter()
            .position(|r| r.robot == robot)
            .unwrap_or_else(|| unreachable!("robot {robot} is not part of this window"))
    }

    /// Robot `robot`'s entry.
    pub fn robot(&mut self, robot: usize) -> &mut RobotWindow {
        let k = self.slot(robot);
        &mut self.record.robots[k]
    }

    /// Robot `robot`'s reasons.
    pub fn reasons(&mut self, robot: usize) -> &mut Reasons {
        let k = self.slot(robot);
        &mut self.reasons[k]
    }

    /// `robot` went for the window.
    pub fn pursue(&mut self, robot: usize) {
        self.robot(robot).pursued = true;
    }

    /// `robot` reached the corridor (or its teammates) at `step`, unless it did earlier.
    pub fn arrive(&mut self, robot: usize, step: u64) {
        self.robot(robot).arrived_step.get_or_insert(step);
    }

    /// The record, closed with `outcome` at `step`. A pursuing robot that had not reached
    /// the corridor when the window met reached its teammate then.
    pub fn close(mut self, outcome: WindowOutcome, step: u64) -> WindowRecord {
        let corridor = self.record.corridor_cells > 0;
        for (r, why) in self.record.robots.iter_mut().zip(&self.reasons) {
            if r.pursued && outcome.met() {
                r.arrived_step.get_or_insert(step);
            }
            r.why_not = if r.pursued {
                None
            } else if !corridor {
                Some(WhyNot::NoCorridor)
            } else if why.nothing_new {
                Some(WhyNot::NothingNew)
            } else if why.not_worth {
                Some(WhyNot::NotWorth)
            } else if why.no_route {
                Some(WhyNot::NoRoute)
            } else if why.other_window {
                Some(WhyNot::OtherWindow)
            } else {
                Some(WhyNot::NotReplanning)
            };
        }
        self.record.outcome = outcome;
        self.record.closed_step = step;
        self.record
    }

    /// The record closed as met: the outcome follows from how many robots pursued it.
    pub fn close_met(self, step: u64) -> WindowRecord {
        let outcome = match self.record.kind {
            WindowKind::Meeting => WindowOutcome::Met,
            WindowKind::Window => match self.record.pursuing() {
                0 => WindowOutcome::MetByChance,
                1 => WindowOutcome::MetOnePursuing,
                _ => WindowOutcome::MetBothPursuing,
            },
        };
        self.close(outcome, step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom() -> GridGeometry {
        GridGeometry::new(10, 10, 0.5, [1.0, 2.0]).unwrap()
    }

    #[test]
    fn names_round_trip() {
        for o in [
            WindowOutcome::MetBothPursuing,
            WindowOutcome::MetOnePursuing,
            WindowOutcome::MetByChance,
            WindowOutcome::Missed,
            WindowOutcome::Met,
            WindowOutcome::TimedOut,
            WindowOutcome::OpenAtEnd,
        ] {
            assert_eq!(WindowOutcome::from_name(o.name()), Some(o));
        }
        for w in [WhyNot::NoCorridor, WhyNot::NoRoute, WhyNot::OtherWindow, WhyNot::NotReplanning] {
            assert_eq!(WhyNot::from_name(w.name()), Some(w));
        }
        assert_eq!(WindowKind::from_name("meeting"), Some(WindowKind::Meeting));
        assert_eq!(WindowOutcome::from_name("met_twice"), None);
    }

    #[test]
    fn the_corridor_centre_is_in_world_metres() {
        let g = geom();
        // Row 0 is the top row: cell (0, 9) is the lower-left one, centred 0.25 m in.
        let p = PendingWindow::new(
            WindowKind::Window,
            [0, 2],
            5,
            100,
            false,
            &[Cell::new(0, 9), Cell::new(2, 9)],
            &g,
        );
        let r = p.close(WindowOutcome::Missed, 130);
        assert_eq!(r.corridor_center_m, Some([1.75, 2.25]));
        assert_eq!(r.corridor_cells, 2);
    }

    #[test]
    fn reasons_and_outcomes() {
        let g = geom();
        let new = |corridor: &[Cell]| {
            PendingWindow::new(WindowKind::Window, [1, 3], 0, 50, false, corridor, &g)
        };
        let c = [Cell::new(1, 1)];
        let mut p = new(&c);
        p.pursue(3);
        p.reasons(1).other_window = true;
        let r = p.close_met(40);
        assert_eq!(r.outcome, WindowOutcome::MetOnePursuing);
        assert_eq!(r.robots[0].why_not, Some(WhyNot::OtherWindow));
        assert_eq!((r.robots[1].why_not, r.robots[1].arrived_step), (None, Some(40)));

        let mut p = new(&c);
        p.reasons(1).other_window = true;
        p.reasons(1).no_route = true;
        p.pursue(3);
        p.arrive(3, 30);
        p.arrive(3, 35);
        let r = p.close(WindowOutcome::Missed, 70);
        assert_eq!(r.robots[0].why_not, Some(WhyNot::NoRoute), "no route comes first");
        assert_eq!(r.robots[1].arrived_step, Some(30), "the first arrival counts");
        assert_eq!(new(&c).close_met(9).outcome, WindowOutcome::MetByChance);
        let r = new(&[]).close(WindowOutcome::OpenAtEnd, 99);
        assert_eq!(r.robots[0].why_not, Some(WhyNot::NoCorridor));
        assert_eq!(r.corridor_center_m, None);
        assert!(!r.outcome.came_due());
    }

    #[test]
    fn canonical_order_is_close_step_then_robots() {
        let g = geom();
        let rec = |a: usize, b: usize, at: u64| {
            PendingWindow::new(WindowKind::Window, [a, b], 0, 9, false, &[], &g)
                .close(WindowOutcome::Missed, at)
        };
        let mut v = vec![rec(1, 2, 20), rec(0, 2, 20), rec(0, 1, 30), rec(0, 1, 10)];
        WindowRecord::sort(&mut v);
        let keys: Vec<(u64, Vec<usize>)> =
            v.iter().map(|r| (r.closed_step, r.robot_ids().collect())).collect();
        assert_eq!(keys, [(10, vec![0, 1]), (20, vec![0, 2]), (20, vec![1, 2]), (30, vec![0, 1])]);
    }
}
