//! Pure algorithms and data for communication-constrained multi-robot exploration.
//!
//! Nothing here reads files or knows about time: parsers take bytes, planners take grids.
//! See `ARCHITECTURE.md` at the repository root for how the pieces fit together.

pub mod analysis;
pub mod auction;
pub mod belief_bits;
pub mod coarse_gain;
pub mod comm;
pub mod connectivity;
pub mod corridor;
pub mod distance_field;
pub mod formats;
pub mod frontier;
pub mod fusion;
pub mod grid;
pub mod los;
pub mod mapgen;
pub mod orienteering;
pub mod paths;
pub mod planning_graph;
pub mod plans;
pub mod regions;
pub mod resample;
pub mod scen;
pub mod sensing;
pub mod utility;
pub mod visibility;

pub use grid::{Belief, BeliefGrid, Cell, Grid, GridError, GridGeometry, Truth, TruthGrid};
