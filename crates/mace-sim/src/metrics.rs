//! Trial metrics (SPEC §8): coverage kept incrementally, per-step records and the
//! communication counters (the per-trial result that gathers them is in `result`).
//!
//! Coverage is measured against the **explorable** cells (free cells connected to the start
//! cell). [`Coverage`] counts, for each explorable cell, how many robots know it free, so the
//! union (global coverage) and the intersection (shared coverage) change in `O(1)` per cell
//! learned instead of a scan of the map every step.

#[cfg(doc)]
use crate::windows::WindowRecord;
use mace_core::grid::{Cell, TruthGrid};

/// The explorable cells of a trial and how many robots know each one free.
#[derive(Debug, Clone)]
pub struct Coverage {
    explorable: Vec<bool>,
    n_explorable: usize,
    known_by: Vec<u8>,
    team_size: u8,
    union: usize,
    shared: usize,
    per_robot: Vec<usize>,
}

/// Free cells connected to `start` (8-connected, no corner cutting), as a mask.
///
/// # Complexity
/// `O(map)` once per trial.
pub fn explorable_mask(truth: &TruthGrid, start: Cell) -> Vec<bool> {
    let geom = truth.geometry();
    match geom.try_idx(start).filter(|_| truth.is_free(start)) {
        Some(s) => {
            let (label, _) = truth.free_components();
            label.iter().map(|&l| l == label[s]).collect()
        }
        None => vec![false; geom.len()],
    }
}

/// The free cells of the largest connected free component, ascending (ties: the component
/// containing the lowest cell index). Start cells are sampled from it.
///
/// # Complexity
/// `O(map)`: one labelling pass.
pub fn largest_component(truth: &TruthGrid) -> Vec<u32> {
    let (label, count) = truth.free_components();
    let mut size = vec![0usize; count];
    for &l in label.iter().filter(|&&l| l != u32::MAX) {
        size[l as usize] += 1;
    }
    // Labels follow each component's first cell, so the lowest label wins a tie.
    let Some(best) = (0..count).max_by_key(|&k| (size[k], std::cmp::Reverse(k))) else {
        return Vec::new();
    };
    (0..label.len() as u32).filter(|&i| label[i as usize] == best as u32).collect()
}

impl Coverage {
    /// Counters for a team of `team_size` starting from `start`.
    pub fn new(truth: &TruthGrid, start: Cell, team_size: usize) -> Self {
        let explorable = explorable_mask(truth, start);
        let n_explorable = explorable.iter().filter(|&&e| e).count();
        Self {
            known_by: vec![0; explorable.len()],
            explorable,
            n_explorable,
            team_size: team_size as u8,
            union: 0,
            shared: 0,
            per_robot: vec![0; team_size],
        }
    }

    /// Robot `robot` now knows cell `idx` free. Must be called once per robot and cell.
    /// Returns whether another robot already knew it (for sensing, that is redundant
    /// exploration).
    #[inline]
    pub fn on_known_free(&mut self, robot: usize, idx: usize) -> bool {
        if !self.explorable[idx] {
            return false;
        }
        let known_before = self.known_by[idx] > 0;
        self.per_robot[robot] += 1;
        self.known_by[idx] += 1;
        if self.known_by[idx] == 1 {
            self.union += 1;
        }
        if self.known_by[idx] == self.team_size {
            self.shared += 1;
        }
        known_before
    }

    /// Number of explorable cells.
    pub fn explorable_count(&self) -> usize {
        self.n_explorable
    }

    /// Whether a cell is explorable.
    pub fn is_explorable(&self, idx: usize) -> bool {
        self.explorable[idx]
    }

    /// Fraction of explorable cells known free by at least one robot.
    pub fn global(&self) -> f64 {
        self.union as f64 / self.n_explorable.max(1) as f64
    }

    /// Fraction of explorable cells known free by every robot.
    pub fn shared(&self) -> f64 {
        self.shared as f64 / self.n_explorable.max(1) as f64
    }

    /// Fraction of explorable cells robot `k` knows free.
    pub fn robot(&self, k: usize) -> f64 {
        self.per_robot[k] as f64 / self.n_explorable.max(1) as f64
    }
}

/// Coverage after one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// The step: the state after `step` steps (0: after the first sensing).
    pub step: u64,
    /// Global coverage (union).
    pub global: f32,
    /// Shared coverage (intersection).
    pub shared: f32,
}

/// Counters of communication events, and of the effort they cost, over a trial.
///
/// The window and meeting counters are counts over the trial's [`WindowRecord`]s
/// (`windows.csv`), exactly: a test reconciles them for every trial.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CommStats {
    /// Link-up events (a pair coming into communication).
    pub link_ups: u32,
    /// Exchanges that changed at least one belief.
    pub exchanges: u32,
    /// Region auctions triggered by a changed fused map.
    pub region_updates: u32,
    /// MACE windows that came due, once per pair: window records whose outcome is a
    /// `met_*` one or `missed` (`windows_successful + windows_missed`).
    pub windows_scheduled: u32,
    /// Robots that pursued a window that came due and reached the corridor or their
    /// teammate, counted per robot: over window records that came due, the robots with an
    /// arrival step. It counts robots where `windows_successful` counts pairs, and a window
    /// met by chance adds to `windows_successful` only, so the two need not be close.
    pub windows_attended: u32,
    /// Windows in which the pair communicated, once per pair, whoever pursued them: window
    /// records with outcome `met_both_pursuing`, `met_one_pursuing` or `met_by_chance`.
    pub windows_successful: u32,
    /// Windows that closed without contact, once per pair: window records with outcome
    /// `missed`.
    pub windows_missed: u32,
    /// Mandatory-rendezvous windows that came due, once per pair and window: window records
    /// with `forced` whose outcome is not `open_at_end`.
    pub forced_rendezvous: u32,
    /// Scheduled whole-team meetings held (Rendezvous): meeting records with outcome `met`.
    /// The team starting together at step 0 is not one.
    pub meetings: u32,
    /// Robot-steps spent heading for a teammate (MACE detours and corridor trips,
    /// Rendezvous returns), summed over robots.
    pub comm_travel_steps: u64,
    /// Robot-steps spent waiting at a corridor or meeting point, summed over robots.
    pub wait_steps: u64,
    /// Explorable cells a robot sensed itself although a teammate already knew them
    /// (redundant exploration), summed over robots.
    pub redundant_cells: u64,
    /// Robot-steps driven towards a default-exploration frontier target, summed over robots.
    pub explore_steps: u64,
    /// Cells new to a robot's belief that it sensed on those steps, summed over robots
    /// (with `explore_steps`, the new cells per robot-step of ordinary exploration, against
    /// windows.csv's `travel_new_cells` / `travel_steps` on the way to a window).
    pub explore_new_cells: u64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use mace_core::formats::movingai;

    #[test]
    fn explorable_respects_corner_cutting() {
        let t = movingai::parse("type octile\nheight 3\nwidth 3\nmap\n.@.\n@.@\n...\n").unwrap();
        let m = explorable_mask(&t, Cell::new(0, 0));
        assert_eq!(m.iter().filter(|&&x| x).count(), 1, "(0,0) is sealed by corners");
        let m = explorable_mask(&t, Cell::new(1, 1));
        assert_eq!(m.iter().filter(|&&x| x).count(), 4);
        assert_eq!(largest_component(&t).len(), 4);
    }

    #[test]
    fn union_and_intersection() {
        let t = movingai::parse("type octile\nheight 1\nwidth 4\nmap\n....\n").unwrap();
        let mut c = Coverage::new(&t, Cell::new(0, 0), 2);
        assert!(!c.on_known_free(0, 0));
        assert!(!c.on_known_free(0, 1));
        assert!(c.on_known_free(1, 1), "robot 0 knew it already");
        assert_eq!(c.global(), 0.5);
        assert_eq!(c.shared(), 0.25);
        assert_eq!(c.robot(1), 0.25);
    }
}
