//! Time for mace: robots, the three strategies, the step loop, trials, seeded parallel
//! batches, metrics and configuration.
//!
//! A [`Trial`] owns the state of one run (robots, coverage counters, scratch buffers) and
//! advances it with [`Trial::step`], whose documentation lists the phases of a step. The
//! strategy is a closed [`Strategy`] enum; all three share default exploration
//! (`explore.rs`). Nothing here reads files: maps and configs arrive parsed.

pub mod batch;
pub mod config;
mod exchange;
mod explore;
mod gain_cache;
pub mod mace;
pub mod metrics;
pub mod observer;
mod params;
mod react;
pub mod rendezvous;
pub mod robot;
pub mod strategy;
pub mod trial;
mod workspace;

pub use batch::{BatchMap, TrialSpec, run_batch, trial_specs};
pub use config::SimConfig;
pub use exchange::Links;
pub use metrics::{CommStats, StepRecord, TrialResult};
pub use observer::{Event, StepObserver};
pub use strategy::Strategy;
pub use trial::{SimError, Trial, start_cell};
