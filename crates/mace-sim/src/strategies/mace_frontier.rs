//! MACE with productive meeting points: the corridor search prefers end points near frontiers.
//!
//! The paper's corridor lies in known space, so a trip there senses little; a corridor bordering
//! frontiers makes the trip explore. Other mechanisms follow `variants:`. See `docs/strategies.md`
//! ("Variants of MACE").
//!
//! This file holds the mechanism: [`Variants::frontier_preferring`] turns it on, and the corridor
//! search of MACE (`mace/corridors.rs`) solves Eq. 5 with the per-vertex [`frontier_penalty`] added
//! to each end point when it is on.

use super::mace::{Mace, Variants};
use crate::config::VariantConfig;
use crate::strategy::StrategyInfo;
use mace_core::distance_field::DistanceField;
use mace_core::frontier::Frontier;
use mace_core::grid::Cell;
use mace_core::planning_graph::PlanningGraph;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-frontier",
    label: "MACE-frontier",
    description: "MACE, corridors near frontiers (variants.frontier_preference, frontier_weight)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::frontier_preferring(&config.variants))),
};

impl Variants {
    /// [`Self::from_config`] with productive meeting points.
    pub fn frontier_preferring(v: &VariantConfig) -> Self {
        Variants { frontier_weight: Some(v.frontier_weight), ..Self::from_config(v) }
    }
}

/// Per vertex of `graph`: `weight` times its path distance (cells, on the belief `free`
/// describes) to the nearest of `frontiers`; a vertex no frontier reaches gets the largest
/// finite value. `None` without frontiers.
pub(super) fn frontier_penalty(
    graph: &PlanningGraph,
    frontiers: &[Frontier],
    weight: f64,
    free: impl Fn(usize) -> bool,
    field: &mut DistanceField,
) -> Option<Vec<f64>> {
    if frontiers.is_empty() {
        return None;
    }
    let reps: Vec<Cell> = frontiers.iter().map(|f| f.rep).collect();
    field.compute(free, &reps, None);
    let mut pen: Vec<f64> =
        (0..graph.vertex_count() as u32).map(|v| field.cells_at(graph.cell(v))).collect();
    let worst = pen.iter().copied().filter(|d| d.is_finite()).fold(0.0, f64::max);
    for p in &mut pen {
        *p = weight * if p.is_finite() { *p } else { worst };
    }
    Some(pen)
}
