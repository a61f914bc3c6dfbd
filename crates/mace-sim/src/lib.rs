//! Time for mace: robots, the strategies, the step loop, trials, seeded parallel batches,
//! metrics and configuration.
//!
//! A [`Trial`] owns the state of one run (robots, coverage counters, scratch buffers) and
//! advances it with [`Trial::step`], whose documentation lists the phases of a step. A
//! [`Strategy`] names a registered strategy; its [`StrategyHooks`] are called at those
//! phases with a [`TrialView`] of the trial (`strategy.rs` explains how to add one). Every
//! strategy shares default exploration (`explore.rs`). A [`StepObserver`] watches a trial
//! through a read-only [`StepState`]. Nothing here reads files: maps and configs arrive
//! parsed.
//!
//! The modules form layers, each using only those below it (`ARCHITECTURE.md` lists them,
//! and `tests/layering.rs` keeps the list true).

pub mod batch;
pub mod config;
pub mod event;
mod exchange;
mod explore;
mod gain_cache;
pub mod metrics;
pub mod observer;
mod params;
mod react;
pub mod result;
pub mod robot;
mod strategies;
pub mod strategy;
pub mod trial;
mod view;
pub mod windows;
mod workspace;

pub use batch::{BatchMap, TrialSpec, run_batch, trial_specs};
pub use config::SimConfig;
pub use event::Event;
pub use exchange::{LinkRule, Links};
pub use metrics::{CommStats, StepRecord};
pub use observer::{StepObserver, StepState};
pub use result::TrialResult;
pub use strategies::{DynamicBuild, RegisterError, Strategy, UnknownStrategy, registered_names};
pub use strategy::{StrategyHooks, StrategyInfo};
pub use trial::{SimError, Trial, start_cell};
pub use view::{Activity, Contact, Route, TrialView};
pub use windows::{RobotWindow, WhyNot, WindowKind, WindowOutcome, WindowRecord};
