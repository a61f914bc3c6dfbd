//! No communication, a reference condition: default exploration (Opportunistic's) with the
//! team linked at the first step only (it starts together and agrees on its first regions)
//! and never again, whatever the communication model. Each robot must then see every cell
//! itself: the lower bound of what communication is worth.

use crate::exchange::LinkRule;
use crate::strategy::{StrategyHooks, StrategyInfo};

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "no-comm",
    label: "No comm",
    description: "reference: default exploration, linked at the start only (the lower bound)",
    records_windows: false,
    build: |_, _| Box::new(NoComm),
};

/// Default exploration, linked at the start only.
struct NoComm;

impl StrategyHooks for NoComm {
    fn link_rule(&self) -> LinkRule {
        LinkRule::StartOnly
    }
}
