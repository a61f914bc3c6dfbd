//! MACE with corridor anchors where the robots will be: each robot's claimed region point instead
//! of the aggregate centroid of its regions.
//!
//! The paper fixes a pair's corridor at the encounter from the all-region centroids, where neither
//! robot is by the time the window opens; the claimed region is where each robot is heading. Other
//! mechanisms follow `variants:`. See `docs/strategies.md` ("Variants of MACE").
//!
//! This file holds the mechanism: [`Variants::anchored`] turns it on, and the corridor search of
//! MACE (`mace/corridors.rs`) takes [`region_anchors`] instead of `clusterAcrossTeam`'s centroids
//! when it is on.

use super::mace::{Mace, Variants};
use crate::config::{CorridorAnchor, VariantConfig};
use crate::strategy::StrategyInfo;
use mace_core::grid::Cell;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-anchor",
    label: "MACE-anchor",
    description: "MACE, corridors anchored at the robots' claimed regions (variants.anchor = region)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::anchored(&config.variants))),
};

impl Variants {
    /// [`Self::from_config`] with corridor anchors at the claimed regions.
    pub fn anchored(v: &VariantConfig) -> Self {
        Variants { anchor: CorridorAnchor::Region, ..Self::from_config(v) }
    }
}

/// Per robot `k`, the point its corridor end is anchored at: its claimed region
/// `anchors[k]` from the latest plans, else `fallback[k]` (where `clusterAcrossTeam` would
/// fall back too), in grid coordinates.
pub(super) fn region_anchors(anchors: &[Option<Cell>], fallback: &[Cell]) -> Vec<[f64; 2]> {
    (0..anchors.len())
        .map(|k| {
            let c = anchors[k].unwrap_or(fallback[k]);
            [f64::from(c.x), f64::from(c.y)]
        })
        .collect()
}
