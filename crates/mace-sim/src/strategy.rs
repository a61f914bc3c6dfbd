//! Strategies: the [`StrategyHooks`] trait a strategy implements and the [`StrategyInfo`]
//! that registers one. The registry of every strategy this build knows, and the `Strategy`
//! handle that names one, are beside the strategies they list (`strategies/`).
//!
//! A strategy is one file under `strategies/` holding a [`StrategyInfo`] and one line in the
//! registry list of `strategies/mod.rs` (the guide in `docs/strategies.md`, below, shows a
//! whole one). Its hooks see the trial only through a [`TrialView`]: the robots, the links,
//! the step, the config and the planning helpers, never the true map, the coverage counters
//! or the trial's own bookkeeping. A program may also register a strategy of its own at run
//! time (`Strategy::register`); the command line accepts every registered name.
#![doc = include_str!("../../../docs/strategies.md")]

use crate::config::SimConfig;
use crate::exchange::LinkRule;
use crate::robot::Target;
use crate::view::{Contact, Route, TrialView};
#[cfg(doc)]
use crate::windows::WindowOutcome;
use crate::windows::WindowRecord;
use mace_core::grid::GridGeometry;

/// What a strategy does at each phase of a step (`Trial::step` lists the phases).
/// Every hook has a default, so a strategy implements only the ones it changes; with none at
/// all it is Opportunistic (default exploration, exchange whenever in communication).
///
/// A hook sees the trial through a [`TrialView`]. Hooks are called in robot order and
/// subteam order, so a strategy that decides from the view alone stays deterministic.
pub trait StrategyHooks: Send {
    /// Phase 1: who is linked. Default: the config's communication model
    /// ([`LinkRule::Model`]); the reference conditions `perfect-comm` and `no-comm` link
    /// everyone always, or only at the start.
    fn link_rule(&self) -> LinkRule {
        LinkRule::Model
    }

    /// Phase 3, before subteam `group` (ascending ids, at least two robots) reacts to its
    /// exchange: whether it must re-auction its regions although its map did not change by
    /// more than `Δm` (Rendezvous does for its meeting).
    fn wants_regions(&mut self, _view: &TrialView<'_, '_>, _group: &[usize]) -> bool {
        false
    }

    /// Phase 3: subteam `group` exchanged maps and plans, and re-auctioned its regions when
    /// `contact.regions_updated` (the regions and fused frontiers are then in the view's
    /// workspace).
    fn on_contact(&mut self, _view: &mut TrialView<'_, '_>, _group: &[usize], _contact: Contact) {}

    /// Phase 4, after every subteam reacted: schedules that passed without contact.
    fn after_contacts(&mut self, _view: &mut TrialView<'_, '_>) {}

    /// Phase 5, for each robot in id order, before it plans (a receded frontier target has
    /// been tracked already): end waits, interrupt targets. A robot that still has a target
    /// or waits afterwards does not plan this step.
    fn before_plan(&mut self, _view: &mut TrialView<'_, '_>, _robot: usize) {}

    /// Phase 5: robot `robot` has no target and does not wait: its next target, as a
    /// [`Route`] made by the view (`None`: it stands still this step).
    fn plan(&mut self, view: &mut TrialView<'_, '_>, robot: usize) -> Option<Route> {
        view.explore(robot)
    }

    /// Phase 6: robot `robot` reached `target`. The target is cleared after this hook.
    fn on_arrival(&mut self, _view: &mut TrialView<'_, '_>, _robot: usize, _target: Target) {}

    /// Phase 8, after moving and sensing, before coverage is recorded
    /// ([`TrialView::activity`] says what each robot did).
    fn end_of_step(&mut self, _view: &mut TrialView<'_, '_>) {}

    /// The trial's window and meeting records (`windows.csv`), in any order: those that
    /// closed, and those still scheduled at step count `end_step` closed as
    /// [`WindowOutcome::OpenAtEnd`] at `end_step`. Default: none.
    fn window_records(&self, _end_step: u64) -> Vec<WindowRecord> {
        Vec::new()
    }
}

/// A registered strategy: its names, and how a trial builds its hooks.
#[derive(Debug, Clone, Copy)]
pub struct StrategyInfo {
    /// Lower-case name used on the command line and in files (`mace`).
    pub name: &'static str,
    /// Label in tables and figures (`MACE`).
    pub label: &'static str,
    /// One line saying what it does (shown by `mace run --help`).
    pub description: &'static str,
    /// Whether its trials keep window or meeting records
    /// ([`StrategyHooks::window_records`]), so a run directory gets `windows.csv`.
    pub records_windows: bool,
    /// The hooks for one trial with `config` on a grid of `geometry` (they may keep
    /// per-trial state).
    pub build: fn(config: &SimConfig, geometry: &GridGeometry) -> Box<dyn StrategyHooks>,
}
