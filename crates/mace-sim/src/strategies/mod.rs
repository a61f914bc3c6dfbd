//! The built-in strategies, one file each, and the registry list that names them. The
//! order of the list is the registry order: it fixes each strategy's [`crate::Strategy`]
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
    mace_anchor,   // MACE variants (issue 12), then their combination
    mace_partner,
    mace_frontier,
    mace_cap,
    mace_adaptive,
}
