//! One robot's state, exactly what Algorithm 1 keeps: belief `m_i`, the map at its last
//! region update `m_prev`, target `τ_i` and path `π_i`, stored plans `p^(i)`, and per
//! teammate `j` the window time `t_c_ij`, missed count, corridor `C_ij` and last contact —
//! plus the waiting state at a communication point and the bookkeeping that keeps updates
//! incremental (the journal of learned cells, the frontier tracker, the gain cache).

use crate::gain_cache::GainCache;
use mace_core::belief_bits::UnknownBits;
use mace_core::distance_field::DistanceField;
use mace_core::frontier::{Frontier, FrontierTracker};
use mace_core::grid::{Belief, BeliefGrid, Cell, GridGeometry};
use mace_core::plans::PlanTable;

/// What a target is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// A frontier picked by default exploration.
    Frontier,
    /// A frontier on a MACE detour route towards teammate `j`'s corridor.
    Detour {
        /// The teammate.
        teammate: usize,
    },
    /// A point of `C_ij`, to meet teammate `j` there.
    CommPoint {
        /// The teammate.
        teammate: usize,
    },
    /// The Rendezvous meeting point.
    Meeting,
    /// A cell that a strategy defined outside this crate chose and that is not a frontier
    /// (a Python strategy's waypoint): followed until reached, counted neither as
    /// exploration nor as travel for communication.
    Point,
}

impl TargetKind {
    /// Whether the target is a frontier (tracked and dropped like one).
    pub fn is_frontier(self) -> bool {
        matches!(self, TargetKind::Frontier | TargetKind::Detour { .. })
    }
}

/// `τ_i`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Target {
    /// The cell to reach.
    pub cell: Cell,
    /// Why.
    pub kind: TargetKind,
}

/// Robot `i`'s view of its schedule with teammate `j` (MACE). Both robots of a pair hold
/// equal copies: they are set together at an encounter and advanced by the same rule.
#[derive(Debug, Clone, PartialEq)]
pub struct PairWindow {
    /// `t_c_ij`: the step of the next communication window.
    pub t_c: u64,
    /// `missed_ij`: windows passed without contact since the last encounter.
    pub missed: u32,
    /// `C_ij`: cells where both robots are sure to be in communication (empty until the
    /// first encounter that computes one).
    pub corridor: Vec<Cell>,
    /// Last step at which the two were in communication.
    pub last_contact: u64,
    /// Robot `i`'s journal length right after that contact's exchange: what it learned
    /// since is what `j` cannot have from it.
    pub contact_journal: usize,
    /// Whether robot `i` went for this window (took a detour, a slack route or a forced
    /// rendezvous).
    pub pursued: bool,
    /// Whether robot `i` reached the corridor (or its teammate) while pursuing the window;
    /// counted as attended when the window closes.
    pub reached: bool,
    /// Whether robot `i` dropped this mandatory rendezvous as too long a trip (the
    /// `mace-cap` variant; never set by the paper's MACE): it no longer plans for it.
    pub dropped: bool,
    /// Path distance from robot `i` to the corridor when last measured (cells), and the step
    /// of that measurement: a mandatory rendezvous departs just in time from it.
    pub dist_cells: f64,
    /// Step at which `dist_cells` was measured.
    pub dist_step: u64,
    /// Robot `i`'s journal length right after its last meeting with `j` (`None` before the
    /// first): a meeting after which both journals are still that long exchanged nothing.
    pub met_journal: Option<usize>,
    /// The last meeting exchanged nothing new, and robot `i` has learned nothing since
    /// (its journal is still `met_journal` long): it does not go for this window
    /// (`schedule::is_open`), so empty meetings cannot keep it from exploring.
    pub idle: bool,
}

/// A robot standing still to meet someone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wait {
    /// The teammate it waits for (MACE), or `None` for the whole team (Rendezvous).
    pub teammate: Option<usize>,
    /// Last step it will wait.
    pub until: u64,
}

/// A Rendezvous robot's copy of the team's meeting schedule (identical on every robot: it
/// is set at a full-team meeting and advanced by the same rule on a timeout).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Meeting {
    /// Where the team meets.
    pub point: Cell,
    /// When, in steps.
    pub at: u64,
    /// Travel allowance added to `Δc` when the meeting was scheduled, steps.
    pub buffer_steps: u64,
    /// The robot is on its way to the meeting.
    pub returning: bool,
    /// Last known path distance from the robot to the point, cells, and the step it was
    /// measured; the robot leaves when `t + distance / speed` reaches `at`.
    pub dist_cells: f64,
    /// Step at which `dist_cells` was measured.
    pub dist_step: u64,
}

/// The distance field from the robot's region point, kept across planning events and
/// updated incrementally as the belief grows (the region point only changes at region
/// updates, so this saves a full field per plan).
#[derive(Debug, Clone)]
pub struct RegionField {
    /// The region point it was computed from.
    pub point: Cell,
    /// The field over believed-free cells.
    pub field: DistanceField,
    /// Journal length the field is up to date with.
    pub journal_len: usize,
}

/// Per-robot counters that end up in the trial result.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotStats {
    /// Distance driven, metres.
    pub distance_m: f64,
    /// Windows this robot pursued and was at the corridor (or in contact) for.
    pub windows_attended: u32,
    /// Times it planned a target.
    pub plans: u32,
    /// Orienteering solves.
    pub vop_solves: u32,
}

/// One robot.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Index in the team.
    pub id: usize,
    /// Current cell (true position; localisation is perfect).
    pub pos: Cell,
    /// `m_i`.
    pub belief: BeliefGrid,
    /// Every cell of `belief` that became known, in order: the robot's knowledge is exactly
    /// these cells, so an exchange only needs the part a teammate has not seen yet.
    pub journal: Vec<u32>,
    /// `synced[j]`: how much of robot `j`'s journal has been fused into this belief.
    pub synced: Vec<usize>,
    /// Frontier cells of `belief`, kept incrementally.
    pub frontiers: FrontierTracker,
    /// `m_prev` as a journal length: the map changed by `journal.len() − map_at_update`
    /// cells since the last region update.
    pub map_at_update: usize,
    /// `τ_i`.
    pub target: Option<Target>,
    /// `π_i`: cells from the current position to the target.
    pub path: Vec<Cell>,
    /// Index in `path` of the next cell to enter.
    pub path_next: usize,
    /// Unspent movement carried to the next step, cells.
    pub carry_cells: f64,
    /// `p^(i)`: plans of every robot, its own included.
    pub plans: PlanTable,
    /// Schedule with each teammate (index = teammate; its own entry is unused).
    pub windows: Vec<PairWindow>,
    /// Waiting at a communication point or meeting point.
    pub wait: Option<Wait>,
    /// Rendezvous schedule (`None` until the first full-team meeting, and for other
    /// strategies).
    pub meeting: Option<Meeting>,
    /// Targets dropped recently, with the step until which they stay excluded.
    pub blacklist: Vec<(Cell, u64)>,
    /// No reachable frontier is left: the robot holds still (it still exchanges).
    pub done: bool,
    /// Cached information gains.
    pub gains: GainCache,
    /// The cells of `belief` that may still be unknown, for sensing: cleared from the
    /// journal, so every unknown cell has its bit.
    pub unknown: UnknownBits,
    /// Field from the region point (allocated on the first region).
    pub region_field: Option<RegionField>,
    /// Frontiers and region points of its last planning (for logs).
    pub last_frontiers: Vec<Frontier>,
    /// Region points of its last planning (for logs).
    pub last_regions: Vec<Cell>,
    /// Counters.
    pub stats: RobotStats,
}

impl Robot {
    /// A robot at `pos` knowing nothing, in a team of `team_size`, with `interval` as `Δc`,
    /// casting gains of range `gain_range_cells` on blocks of `gain_factor` cells.
    pub fn new(
        id: usize,
        team_size: usize,
        pos: Cell,
        geom: &GridGeometry,
        interval: u64,
        gain_range_cells: f64,
        gain_factor: u32,
    ) -> Self {
        Self {
            id,
            pos,
            belief: BeliefGrid::unknown(*geom),
            journal: Vec::new(),
            synced: vec![0; team_size],
            frontiers: FrontierTracker::new(geom),
            map_at_update: 0,
            target: None,
            path: Vec::new(),
            path_next: 0,
            carry_cells: 0.0,
            plans: PlanTable::new(team_size),
            windows: (0..team_size)
                .map(|_| PairWindow {
                    t_c: interval,
                    missed: 0,
                    corridor: Vec::new(),
                    last_contact: 0,
                    contact_journal: 0,
                    pursued: false,
                    reached: false,
                    dropped: false,
                    dist_cells: f64::INFINITY,
                    dist_step: 0,
                    met_journal: None,
                    idle: false,
                })
                .collect(),
            wait: None,
            meeting: None,
            blacklist: Vec::new(),
            done: false,
            gains: GainCache::new(geom, gain_range_cells, gain_factor),
            unknown: UnknownBits::all(geom),
            region_field: None,
            last_frontiers: Vec::new(),
            last_regions: Vec::new(),
            stats: RobotStats::default(),
        }
    }

    /// Cells learned since the last region update.
    pub fn map_change(&self) -> usize {
        self.journal.len() - self.map_at_update
    }

    /// Clears the target and path.
    pub fn clear_target(&mut self) {
        self.target = None;
        self.path.clear();
        self.path_next = 0;
    }

    /// Sets a target with its path (`path[0]` must be the current position).
    pub fn set_target(&mut self, target: Target, path: &[Cell]) {
        self.target = Some(target);
        self.path.clear();
        self.path.extend_from_slice(path);
        self.path_next = usize::from(self.path.first() == Some(&self.pos));
    }

    /// Whether `cell` (or a cell within 2 of it) was dropped recently.
    pub fn is_blacklisted(&self, cell: Cell, now: u64) -> bool {
        self.blacklist.iter().any(|&(c, until)| until > now && c.dist2_cells(cell) <= 4)
    }

    /// The field from region point `q`, brought up to date with the belief: recomputed when
    /// the region changed, otherwise extended with the cells learned since (exact either
    /// way, see [`DistanceField::add_passable`]).
    pub fn region_field(&mut self, q: Cell) -> &DistanceField {
        let Robot { belief, journal, region_field, .. } = self;
        let passable = |i: usize| belief.at(i) == Belief::Free;
        let rf = region_field.get_or_insert_with(|| RegionField {
            point: q,
            field: DistanceField::new(belief.geometry()),
            journal_len: usize::MAX,
        });
        if rf.point != q || rf.journal_len > journal.len() {
            rf.field.compute(passable, &[q], None);
            rf.point = q;
        } else {
            rf.field.add_passable(passable, &journal[rf.journal_len..]);
        }
        rf.journal_len = journal.len();
        &rf.field
    }

    /// Processes journal entries from `from` on: frontier tracker, gain-cache stamps, and
    /// `on_free(cell_idx)` for each cell that became known free (for coverage counts).
    pub fn absorb_journal_tail(&mut self, from: usize, mut on_free: impl FnMut(usize)) {
        let stamp = self.journal.len() as u32;
        for k in from..self.journal.len() {
            let i = self.journal[k] as usize;
            self.frontiers.on_change(&self.belief, i);
            self.gains.touch(i, stamp, self.belief.at(i));
            self.unknown.known(i);
            if self.belief.at(i) == Belief::Free {
                on_free(i);
            }
        }
    }
}
