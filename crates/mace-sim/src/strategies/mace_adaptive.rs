//! MACE-adaptive: the combination of MACE variants chosen on the tuning seeds 100–119
//! (`docs/tuning.md` says what was tried and why this set).
//!
//! See `docs/strategies.md` ("Variants of MACE") for each mechanism. Mechanisms outside the
//! set follow `variants:`.

use super::mace::{Mace, Variants};
use crate::strategy::StrategyInfo;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-adaptive",
    label: "MACE-adaptive",
    description: "MACE with the variant set chosen on tuning seeds: partner-aware pursuit (docs/tuning.md)",
    records_windows: true,
    build: |config, geom| {
        Box::new(Mace::with_variants(config, geom, Variants::adaptive(&config.variants)))
    },
};
