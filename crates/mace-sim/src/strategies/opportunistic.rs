//! Opportunistic (paper Sec. V-B, SPEC §7): default exploration only, exchanging whenever
//! in communication. It changes no hook: the defaults of [`StrategyHooks`] are this
//! strategy.

use crate::strategy::{StrategyHooks, StrategyInfo};

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "opportunistic",
    label: "Opportunistic",
    description: "default exploration only; exchange whenever in communication",
    records_windows: false,
    build: |_, _| Box::new(Opportunistic),
};

/// Opportunistic's hooks: all defaults.
struct Opportunistic;

impl StrategyHooks for Opportunistic {}
