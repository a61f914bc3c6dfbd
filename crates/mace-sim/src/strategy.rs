//! The three exploration strategies as a closed enum: adding one breaks the build wherever
//! it must be handled (the step loop's `match`es in `trial.rs`, `mace.rs`, `rendezvous.rs`).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How a team coordinates communication. All three share default exploration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// Communication windows, orienteering detours, waiting, mandatory rendezvous.
    Mace,
    /// Whole-team meetings at the frontier centre of mass, every `Δc` steps of exploration.
    Rendezvous,
    /// Default exploration only; exchange whenever in communication.
    Opportunistic,
}

impl Strategy {
    /// Every strategy, in report order.
    pub const ALL: [Strategy; 3] = [Strategy::Mace, Strategy::Rendezvous, Strategy::Opportunistic];

    /// The lower-case name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Mace => "mace",
            Strategy::Rendezvous => "rendezvous",
            Strategy::Opportunistic => "opportunistic",
        }
    }
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown strategy name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown strategy `{0}` (expected mace, rendezvous or opportunistic)")]
pub struct UnknownStrategy(pub String);

impl FromStr for Strategy {
    type Err = UnknownStrategy;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "mace" => Ok(Strategy::Mace),
            "rendezvous" => Ok(Strategy::Rendezvous),
            "opportunistic" => Ok(Strategy::Opportunistic),
            _ => Err(UnknownStrategy(s.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for s in Strategy::ALL {
            assert_eq!(s.name().parse::<Strategy>().unwrap(), s);
        }
        assert!("nope".parse::<Strategy>().is_err());
    }
}
