//! MACE with a cap on mandatory trips: a forced trip longer than a fraction of Δc is dropped and
//! the window passes as missed.
//!
//! Mandatory rendezvous are most of MACE's window travel and their cost and benefit about cancel;
//! the longest trips cost the most. Other mechanisms follow `variants:`. See `docs/strategies.md`
//! ("Variants of MACE").
//!
//! This file holds the mechanism: [`Variants::capped`] turns it on, and MACE's detour decision
//! (`mace/detour.rs`) drops a mandatory trip that [`exceeds_cap`] when it is on.

use super::mace::{Mace, Variants};
use crate::config::{SimConfig, VariantConfig};
use crate::strategy::StrategyInfo;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-cap",
    label: "MACE-cap",
    description: "MACE, mandatory trips longer than cap_fraction·Δc dropped (variants.cap_trips)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::capped(&config.variants))),
};

impl Variants {
    /// [`Self::from_config`] with capped mandatory trips.
    pub fn capped(v: &VariantConfig) -> Self {
        Variants { cap_fraction: Some(v.cap_fraction), ..Self::from_config(v) }
    }
}

/// Whether a trip to a corridor `nearest_cells` away, at `speed_cells` per step, takes more
/// than `fraction · Δc` steps.
pub(super) fn exceeds_cap(
    nearest_cells: f64,
    speed_cells: f64,
    fraction: f64,
    cfg: &SimConfig,
) -> bool {
    nearest_cells / speed_cells > fraction * cfg.windows.interval_steps as f64
}
