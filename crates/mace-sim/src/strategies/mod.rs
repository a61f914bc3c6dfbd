//! The built-in strategies, one file each, the registry list that names them, and the
//! registry itself (`registry.rs`: the [`Strategy`] handle, run-time registration). The
//! order of the list is the registry order: it fixes each strategy's [`Strategy`]
//! handle and the order of reports, so the paper's three come first, in report order, and a
//! new strategy goes at the end.

use crate::strategy::StrategyInfo;

/// Declares each module and lists its `INFO` in the registry, in order: adding a strategy
/// is its file plus one line here.
macro_rules! registry {
    ($($module:ident),* $(,)?) => {
        $(mod $module;)*
        /// Every built-in strategy, in registry order.
        pub(crate) const BUILTIN: &[&StrategyInfo] = &[$(&$module::INFO),*];
    };
}

registry! {
    mace,          // Strategy::Mace
    rendezvous,    // Strategy::Rendezvous
    opportunistic, // Strategy::Opportunistic
    perfect_comm,  // Strategy::PerfectComm: the two reference conditions that bound what
    no_comm,       // Strategy::NoComm        communication is worth
    mace_anchor,   // MACE variants, then their combination
    mace_partner,
    mace_frontier,
    mace_cap,
    mace_adaptive,
    mace_value,
}

mod registry;
pub use registry::{DynamicBuild, RegisterError, Strategy, UnknownStrategy, registered_names};
