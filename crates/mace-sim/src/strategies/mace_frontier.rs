//! MACE with productive meeting points: the corridor search prefers end points near frontiers.
//!
//! The paper's corridor lies in known space, so a trip there senses little; a corridor bordering frontiers makes the trip explore. Other mechanisms follow `variants:`. See `docs/strategies.md` ("Variants of MACE").

use super::mace::{Mace, Variants};
use crate::strategy::StrategyInfo;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-frontier",
    label: "MACE-frontier",
    description: "MACE, corridors near frontiers (variants.frontier_preference, frontier_weight)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::frontier_preferring(&config.variants))),
};
