//! The outcome of one trial ([`TrialResult`], SPEC §8): what `summary.csv`, `progress.csv`
//! and `windows.csv` hold for it, made by `Trial::result` from the measurements of
//! `metrics` and the strategy's window records.

use crate::metrics::{CommStats, StepRecord};
use crate::strategies::Strategy;
use crate::windows::WindowRecord;
use mace_core::grid::Cell;

/// The outcome of one trial.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    /// Map name.
    pub map: String,
    /// Strategy name.
    pub strategy: Strategy,
    /// Seed.
    pub seed: u64,
    /// The team's start cell.
    pub start: Cell,
    /// Whether shared coverage reached the target before `max_steps`.
    pub finished: bool,
    /// Steps taken (the finish step when finished).
    pub steps: u64,
    /// Global coverage at the end.
    pub global_coverage: f64,
    /// Shared coverage at the end.
    pub shared_coverage: f64,
    /// Distance per robot, metres.
    pub distance_m: Vec<f64>,
    /// Communication counters.
    pub comm: CommStats,
    /// Coverage after the first sensing (step 0) and after every step.
    pub progress: Vec<StepRecord>,
    /// Every MACE window and Rendezvous meeting, in canonical order (closing step, then
    /// robots); windows still scheduled at the end close as `open_at_end` at `steps`.
    pub windows: Vec<WindowRecord>,
    /// Wall-clock seconds spent choosing targets (all robots). Not deterministic: excluded
    /// from equality checks between runs.
    pub planner_s: f64,
    /// Wall-clock seconds for the whole trial. Not deterministic either.
    pub wall_s: f64,
}

impl TrialResult {
    /// The result without its wall-clock fields, for comparing runs.
    pub fn deterministic_part(&self) -> TrialResult {
        TrialResult { planner_s: 0.0, wall_s: 0.0, ..self.clone() }
    }
}
