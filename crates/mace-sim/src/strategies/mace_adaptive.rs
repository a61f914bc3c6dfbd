//! MACE-adaptive: the combination of MACE variants chosen on the tuning seeds 100–119
//! (`docs/tuning-by-hand.md` says what was tried and why this set).
//!
//! See `docs/strategies.md` ("Variants of MACE") for each mechanism. Mechanisms outside the set
//! follow `variants:`. This file holds the combination, [`Variants::adaptive`]; the mechanism it
//! turns on, partner-aware pursuit, lives in `mace_partner.rs`.

use super::mace::{Mace, Variants};
use crate::config::VariantConfig;
use crate::strategy::StrategyInfo;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-adaptive",
    label: "MACE-adaptive",
    description: "MACE with the variant set chosen on tuning seeds: partner-aware pursuit (docs/tuning-by-hand.md)",
    records_windows: true,
    build: |config, geom| {
        Box::new(Mace::with_variants(config, geom, Variants::adaptive(&config.variants)))
    },
};

impl Variants {
    /// `mace-adaptive`: the combination chosen on the tuning seeds 100–119
    /// (`docs/tuning-by-hand.md`, "MACE variants"): of the single mechanisms and the combinations
    /// tried, partner-aware pursuit alone had the lowest mean change in finish time against
    /// the paper's MACE over the four shipped maps; adding frontier-preferring corridors,
    /// region anchors or the cap made that mean worse. The other mechanisms follow `v`.
    pub fn adaptive(v: &VariantConfig) -> Self {
        Self::partner_aware(v)
    }
}
