//! MACE with a cap on mandatory trips: a forced trip longer than a fraction of Δc is dropped and the window passes as missed.
//!
//! Mandatory rendezvous are most of MACE's window travel and their cost and benefit about cancel; the longest trips cost the most. Other mechanisms follow `variants:`. See `docs/strategies.md` ("Variants of MACE").

use super::mace::{Mace, Variants};
use crate::strategy::StrategyInfo;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-cap",
    label: "MACE-cap",
    description: "MACE, mandatory trips longer than cap_fraction·Δc dropped (variants.cap_trips)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::capped(&config.variants))),
};
