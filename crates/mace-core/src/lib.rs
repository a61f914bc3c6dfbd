//! Pure algorithms and data for communication-constrained multi-robot exploration.
//!
//! Nothing here reads files or knows about time: parsers take bytes, planners take grids.
//! See `ARCHITECTURE.md` at the repository root for how the pieces fit together.

pub mod formats;
pub mod grid;
pub mod los;
pub mod mapgen;
pub mod paths;
pub mod visibility;

pub use grid::{Belief, BeliefGrid, Cell, Grid, GridError, GridGeometry, Truth, TruthGrid};
