//! Perfect communication, a reference condition: default exploration (Opportunistic's) with
//! every robot linked to every other at every step, whatever the communication model. With
//! `no-comm` it bounds what a communication strategy can win on a map: the captured share
//! of a strategy is measured against the gap between Opportunistic and this condition.

use crate::exchange::LinkRule;
use crate::strategy::{StrategyHooks, StrategyInfo};

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "perfect-comm",
    label: "Perfect comm",
    description: "reference: default exploration, every robot always linked (the upper bound)",
    records_windows: false,
    build: |_, _| Box::new(PerfectComm),
};

/// Default exploration, always linked.
struct PerfectComm;

impl StrategyHooks for PerfectComm {
    fn link_rule(&self) -> LinkRule {
        LinkRule::Always
    }
}
