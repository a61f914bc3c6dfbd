//! The [`Event`]s a step reports: links coming and going, exchanges, region updates, and
//! what the strategies did (windows, detours, meetings). The step loop, the reaction phase
//! and the strategies' hooks push them; observers and logs read them. A leaf: it names only
//! `mace_core` cells, so every phase can report without knowing who listens.

/// Something that happened during a step.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// Robots `a < b` came into communication.
    LinkUp {
        /// Lower robot id.
        a: usize,
        /// Higher robot id.
        b: usize,
    },
    /// Robots `a < b` lost communication.
    LinkDown {
        /// Lower robot id.
        a: usize,
        /// Higher robot id.
        b: usize,
    },
    /// A subteam exchanged maps and plans; `changed` cells changed over all its beliefs.
    Exchange {
        /// Robot ids of the subteam, ascending.
        members: Vec<usize>,
        /// Belief cells changed by the exchange, summed over members.
        changed: usize,
    },
    /// A subteam re-auctioned its regions after its fused map changed enough.
    RegionsUpdated {
        /// Robot ids of the subteam.
        members: Vec<usize>,
    },
    /// MACE: a new window and corridor for the pair `(a, b)`.
    WindowScheduled {
        /// Lower robot id.
        a: usize,
        /// Higher robot id.
        b: usize,
        /// Step of the window.
        t_c: u64,
        /// Corridor length in cells.
        corridor_cells: usize,
    },
    /// MACE: the pair communicated during its window.
    WindowSuccess {
        /// Lower robot id.
        a: usize,
        /// Higher robot id.
        b: usize,
    },
    /// MACE: the pair's window closed without contact.
    WindowMissed {
        /// Lower robot id.
        a: usize,
        /// Higher robot id.
        b: usize,
        /// Missed count after this miss.
        missed: u32,
    },
    /// MACE: the pair owes a mandatory rendezvous at its next window.
    ForcedRendezvous {
        /// Lower robot id.
        a: usize,
        /// Higher robot id.
        b: usize,
    },
    /// MACE: robot `robot` chose a detour (or a slack route) towards `teammate`.
    Detour {
        /// The robot.
        robot: usize,
        /// The teammate it heads for.
        teammate: usize,
        /// Route length planned, cells.
        length_cells: f64,
        /// Whether it is the slack fallback (straight to the corridor).
        slack: bool,
    },
    /// Rendezvous: the whole team met; the next meeting is at `point` at step `at`.
    Meeting {
        /// Next meeting point.
        point: mace_core::Cell,
        /// Next meeting step.
        at: u64,
    },
    /// Robot `robot` has no reachable frontier left.
    RobotDone {
        /// The robot.
        robot: usize,
    },
}
