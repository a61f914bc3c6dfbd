//! MACE with corridor anchors where the robots will be: each robot's claimed region point instead of the aggregate centroid of its regions.
//!
//! The paper fixes a pair's corridor at the encounter from the all-region centroids, where neither robot is by the time the window opens; the claimed region is where each robot is heading. Other mechanisms follow `variants:`. See `docs/strategies.md` ("Variants of MACE").

use super::mace::{Mace, Variants};
use crate::strategy::StrategyInfo;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-anchor",
    label: "MACE-anchor",
    description: "MACE, corridors anchored at the robots' claimed regions (variants.anchor = region)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::anchored(&config.variants))),
};
