//! MACE with partner-aware pursuit: an unforced window is pursued only when the partner, from its
//! last known plan, could reach the corridor in time too.
//!
//! A robot that pursues alone reaches the corridor and waits for a partner that never comes; this
//! skips those trips. Other mechanisms follow `variants:`. See `docs/strategies.md` ("Variants of
//! MACE").
//!
//! This file holds the mechanism: [`Variants::partner_aware`] turns it on, and MACE's detour
//! decision (`mace/detour.rs`) asks [`partner_cannot_make_it`] before it plans for an unforced
//! window when it is on.

use super::mace::{Mace, Variants};
use crate::config::VariantConfig;
use crate::strategy::StrategyInfo;
use mace_core::grid::Cell;
use mace_core::plans::PlanTable;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace-partner",
    label: "MACE-partner",
    description: "MACE, pursue a window only if the partner's estimate fits too (variants.partner_aware)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::with_variants(config, geom, Variants::partner_aware(&config.variants))),
};

impl Variants {
    /// [`Self::from_config`] with partner-aware pursuit.
    pub fn partner_aware(v: &VariantConfig) -> Self {
        Variants { partner_aware: true, ..Self::from_config(v) }
    }
}

/// Whether partner `j`, from where its last known plan in `plans` sends it (its frontier,
/// else its region), surely cannot reach `corridor` within `budget + slack` cells: its
/// straight-line (octile) distance, a lower bound, exceeds them. A partner with no known
/// plan is given the benefit of the doubt.
pub(super) fn partner_cannot_make_it(
    plans: &PlanTable,
    j: usize,
    corridor: &[Cell],
    budget: f64,
    slack: f64,
) -> bool {
    let Some(at) = plans.get(j).and_then(|p| p.frontier.or(p.region)) else {
        return false;
    };
    let d = corridor.iter().map(|&c| at.octile_cells(c)).fold(f64::INFINITY, f64::min);
    d > budget + slack
}
