//! MACE with partner-aware pursuit: an unforced window is pursued only when the partner, from its last known plan, could reach the corridor in time too.
//!
//! A robot that pursues alone reaches the corridor and waits for a partner that never comes; this skips those trips. Other mechanisms follow `variants:`. See `docs/strategies.md` ("Variants of MACE").

use super::mace::{Mace, Variants};
use crate::strategy::StrategyInfo;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-partner",
    label: "MACE-partner",
    description: "MACE, pursue a window only if the partner's estimate fits too (variants.partner_aware)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::partner_aware(&config.variants))),
};
