//! Per-step observation of a trial: the [`StepObserver`] trait (no-op defaults, `()` is the
//! null observer) and the [`StepState`] it is shown. The MCAP writer and the progress display
//! in the CLI implement it; the simulation never knows what is listening.
//!
//! An observer sees a read-only [`StepState`] of the trial (the robots, the true map, the
//! coverage counters, the links, the config and what names the trial), never the trial
//! itself: it cannot change the run, and this module needs nothing of the step loop.

use crate::config::SimConfig;
use crate::event::Event;
use crate::exchange::Links;
use crate::metrics::Coverage;
use crate::result::TrialResult;
use crate::robot::Robot;
use crate::strategies::Strategy;
use mace_core::grid::{Cell, TruthGrid};

/// What an observer sees of a trial after its first sensing or after a step: read-only
/// borrows of the trial's state (`Trial::state` makes one at any time).
#[derive(Debug, Clone, Copy)]
pub struct StepState<'s> {
    pub(crate) step: u64,
    pub(crate) map_name: &'s str,
    pub(crate) strategy: Strategy,
    pub(crate) seed: u64,
    pub(crate) start: Cell,
    pub(crate) config: &'s SimConfig,
    pub(crate) truth: &'s TruthGrid,
    pub(crate) robots: &'s [Robot],
    pub(crate) coverage: &'s Coverage,
    pub(crate) links: &'s Links,
}

impl<'s> StepState<'s> {
    /// Steps taken so far (0 after the first sensing).
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// The map's name, as results name it.
    pub fn map_name(&self) -> &'s str {
        self.map_name
    }

    /// The strategy.
    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// The trial's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The team's start cell.
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The trial's config.
    pub fn config(&self) -> &'s SimConfig {
        self.config
    }

    /// The true map.
    pub fn truth(&self) -> &'s TruthGrid {
        self.truth
    }

    /// The robots, by id.
    pub fn robots(&self) -> &'s [Robot] {
        self.robots
    }

    /// Coverage counters.
    pub fn coverage(&self) -> &'s Coverage {
        self.coverage
    }

    /// The links of the last step (on true positions).
    pub fn links(&self) -> &'s Links {
        self.links
    }
}

/// Watches a trial step by step. Every method has a no-op default.
pub trait StepObserver {
    /// Called once after the first sensing, before any step (`state.step_count() == 0`).
    fn on_start(&mut self, _state: &StepState<'_>) {}
    /// Called after every step with that step's events.
    fn on_step(&mut self, _state: &StepState<'_>, _events: &[Event]) {}
    /// Called once when the trial ends.
    fn on_finish(&mut self, _state: &StepState<'_>, _result: &TrialResult) {}
}

/// The null observer.
impl StepObserver for () {}
