//! The registry: every strategy this build knows (the built-in list of `strategies/mod.rs`,
//! then those a program registers at run time) and the [`Strategy`] handle that names one.
//!
//! [`Strategy`] is a small `Copy` handle (the strategy's index in the registry), ordered by
//! registry position, which is also report order. [`Strategy::ALL`] is the paper's three.

use super::BUILTIN;
use crate::config::SimConfig;
use crate::strategy::{StrategyHooks, StrategyInfo};
use mace_core::grid::GridGeometry;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;
use std::sync::{Arc, RwLock};

/// How a strategy registered with [`Strategy::register_dynamic`] builds its hooks: a
/// closure, which may hold state of its own (a Python object, for the Python package).
pub type DynamicBuild =
    Arc<dyn Fn(&SimConfig, &GridGeometry) -> Box<dyn StrategyHooks> + Send + Sync>;

/// A strategy registered at run time: its entry, and for one registered with
/// [`Strategy::register_dynamic`] the closure that builds its hooks (replaceable).
struct Extra {
    info: &'static StrategyInfo,
    dynamic: Option<DynamicBuild>,
}

/// Strategies registered at run time, after the built-in ones.
static EXTRA: RwLock<Vec<Extra>> = RwLock::new(Vec::new());

fn extra() -> std::sync::RwLockReadGuard<'static, Vec<Extra>> {
    // The list only grows by whole entries, so a panic elsewhere cannot leave it torn.
    EXTRA.read().unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn extra_mut() -> std::sync::RwLockWriteGuard<'static, Vec<Extra>> {
    EXTRA.write().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The `build` of a dynamic strategy's entry: never called, [`Strategy::build`] calls the
/// registered closure instead.
fn built_by_closure(_: &SimConfig, _: &GridGeometry) -> Box<dyn StrategyHooks> {
    panic!("a strategy registered with Strategy::register_dynamic is built by Strategy::build")
}

/// Whether `name` may name a strategy: a lower-case word (`[a-z0-9_-]+`, as used in file
/// names and on the command line) that is not a set name.
fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_')
        && !Strategy::SET_NAMES.contains(&name)
}

/// A strategy: a handle on a registered [`StrategyInfo`]. `Copy`, compared and ordered by
/// registry position (the built-in strategies first, in report order), written and read as
/// its name.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Strategy(u16);

#[allow(non_upper_case_globals)]
impl Strategy {
    /// MACE: communication windows, orienteering detours, waiting, mandatory rendezvous.
    pub const Mace: Strategy = Strategy(0);
    /// Whole-team meetings at the frontier centre of mass, every `Δc` steps of exploration.
    pub const Rendezvous: Strategy = Strategy(1);
    /// Default exploration only; exchange whenever in communication.
    pub const Opportunistic: Strategy = Strategy(2);
    /// Reference condition: default exploration with every robot always linked.
    pub const PerfectComm: Strategy = Strategy(3);
    /// Reference condition: default exploration, linked at the start only.
    pub const NoComm: Strategy = Strategy(4);

    /// The paper's three strategies, in report order (what `--strategy paper` runs).
    pub const ALL: [Strategy; 3] = [Strategy::Mace, Strategy::Rendezvous, Strategy::Opportunistic];

    /// The two reference conditions that bound what communication is worth on a map,
    /// perfect communication and none, in report order.
    pub const BOUNDS: [Strategy; 2] = [Strategy::PerfectComm, Strategy::NoComm];

    /// Names the command line gives to sets of strategies (`mace run --strategy`), which no
    /// strategy may take.
    pub const SET_NAMES: [&'static str; 3] = ["all", "paper", "bounds"];

    /// Every registered strategy, in registry order: the built-in ones, then those
    /// registered at run time.
    pub fn registered() -> Vec<Strategy> {
        let n = BUILTIN.len() + extra().len();
        (0..n as u16).map(Strategy).collect()
    }

    /// The registered strategy called `name` (case-insensitive, surrounding space ignored).
    pub fn by_name(name: &str) -> Option<Strategy> {
        let name = name.trim();
        let builtin = BUILTIN;
        let found = builtin.iter().position(|i| i.name.eq_ignore_ascii_case(name)).or_else(|| {
            extra()
                .iter()
                .position(|e| e.info.name.eq_ignore_ascii_case(name))
                .map(|k| builtin.len() + k)
        });
        found.map(|k| Strategy(k as u16))
    }

    /// Registers a strategy defined outside this crate and returns its handle. Registering
    /// the same `info` again returns the same handle.
    ///
    /// # Errors
    /// When another strategy already has the name, or the name is not a lower-case word
    /// (`[a-z0-9_-]+`, as used in file names and on the command line).
    pub fn register(info: &'static StrategyInfo) -> Result<Strategy, RegisterError> {
        if !valid_name(info.name) {
            return Err(RegisterError::BadName(info.name.to_string()));
        }
        let mut list = extra_mut();
        let builtin = BUILTIN;
        if let Some(k) = list.iter().position(|e| std::ptr::eq(e.info, info)) {
            return Ok(Strategy((builtin.len() + k) as u16));
        }
        if builtin
            .iter()
            .map(|i| i.name)
            .chain(list.iter().map(|e| e.info.name))
            .any(|n| n == info.name)
        {
            return Err(RegisterError::Taken(info.name.to_string()));
        }
        list.push(Extra { info, dynamic: None });
        Ok(Strategy((builtin.len() + list.len() - 1) as u16))
    }

    /// Registers a strategy whose hooks a closure builds (one that holds state, such as a
    /// Python object) and returns its handle. Registering the same name again this way
    /// replaces the closure (the label and description stay the first ones) and returns the
    /// same handle, so a program may redefine its strategy; trials built afterwards use the
    /// new closure.
    ///
    /// # Errors
    /// As [`Strategy::register`]: a bad name, or a name taken by a built-in strategy or by
    /// one registered with [`Strategy::register`].
    pub fn register_dynamic(
        name: &str,
        label: &str,
        description: &str,
        build: DynamicBuild,
    ) -> Result<Strategy, RegisterError> {
        if !valid_name(name) {
            return Err(RegisterError::BadName(name.to_string()));
        }
        let builtin = BUILTIN;
        if builtin.iter().any(|i| i.name == name) {
            return Err(RegisterError::Taken(name.to_string()));
        }
        let mut list = extra_mut();
        if let Some(k) = list.iter().position(|e| e.info.name == name) {
            let entry = &mut list[k];
            if entry.dynamic.is_none() {
                return Err(RegisterError::Taken(name.to_string()));
            }
            entry.dynamic = Some(build);
            return Ok(Strategy((builtin.len() + k) as u16));
        }
        // One entry per name for the life of the process (handles are never invalidated).
        let info: &'static StrategyInfo = Box::leak(Box::new(StrategyInfo {
            name: Box::leak(name.to_string().into_boxed_str()),
            label: Box::leak(label.to_string().into_boxed_str()),
            description: Box::leak(description.to_string().into_boxed_str()),
            records_windows: false,
            build: built_by_closure,
        }));
        list.push(Extra { info, dynamic: Some(build) });
        Ok(Strategy((builtin.len() + list.len() - 1) as u16))
    }

    /// Its registry entry.
    pub fn info(self) -> &'static StrategyInfo {
        let builtin = BUILTIN;
        let k = usize::from(self.0);
        match builtin.get(k) {
            Some(info) => info,
            // Handles are only made for registered entries, and entries are never removed.
            None => extra()[k - builtin.len()].info,
        }
    }

    /// The lower-case name used on the command line and in files.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The label in tables and figures ("MACE", "Rendezvous", "Opportunistic").
    pub fn label(self) -> &'static str {
        self.info().label
    }

    /// One line saying what it does.
    pub fn description(self) -> &'static str {
        self.info().description
    }

    /// Whether its trials keep window or meeting records (`windows.csv`).
    pub fn records_windows(self) -> bool {
        self.info().records_windows
    }

    /// The hooks of one trial of this strategy.
    pub fn build(self, config: &SimConfig, geometry: &GridGeometry) -> Box<dyn StrategyHooks> {
        let builtin = BUILTIN;
        let k = usize::from(self.0);
        if k >= builtin.len() {
            let dynamic = extra()[k - builtin.len()].dynamic.clone();
            if let Some(build) = dynamic {
                return build(config, geometry);
            }
        }
        (self.info().build)(config, geometry)
    }
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Debug for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Strategy({})", self.name())
    }
}

/// The registered names, comma-separated (for messages).
pub fn registered_names() -> String {
    Strategy::registered().iter().map(|s| s.name()).collect::<Vec<_>>().join(", ")
}

/// An unknown strategy name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown strategy `{name}` (registered: {known})")]
pub struct UnknownStrategy {
    /// The name given.
    pub name: String,
    /// The registered names when it was looked up.
    pub known: String,
}

/// Why [`Strategy::register`] refused a strategy.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegisterError {
    /// Another registered strategy has this name.
    #[error("a strategy named `{0}` is already registered")]
    Taken(String),
    /// The name is empty, a set name (`all`, `paper`, `bounds`), or not lower-case letters,
    /// digits, `-` and `_`.
    #[error(
        "`{0}` is not a strategy name (lower-case letters, digits, `-`, `_`; not `all`, `paper` or `bounds`)"
    )]
    BadName(String),
}

impl FromStr for Strategy {
    type Err = UnknownStrategy;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Strategy::by_name(s)
            .ok_or_else(|| UnknownStrategy { name: s.to_string(), known: registered_names() })
    }
}

impl Serialize for Strategy {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Strategy {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let name = String::deserialize(deserializer)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for s in Strategy::registered() {
            assert_eq!(s.name().parse::<Strategy>().unwrap(), s);
            assert_eq!(format!("{s}"), s.name());
        }
        assert_eq!(" MACE ".parse::<Strategy>().unwrap(), Strategy::Mace);
        let e = "nope".parse::<Strategy>().unwrap_err();
        assert!(e.to_string().contains("mace, rendezvous, opportunistic"), "{e}");
    }

    #[test]
    fn the_paper_three_come_first_in_report_order() {
        let names: Vec<&str> = Strategy::ALL.iter().map(|s| s.name()).collect();
        assert_eq!(names, ["mace", "rendezvous", "opportunistic"]);
        let labels: Vec<&str> = Strategy::ALL.iter().map(|s| s.label()).collect();
        assert_eq!(labels, ["MACE", "Rendezvous", "Opportunistic"]);
        assert_eq!(Strategy::registered()[..3], Strategy::ALL);
        assert!(
            Strategy::Mace < Strategy::Rendezvous && Strategy::Rendezvous < Strategy::Opportunistic
        );
        assert!(Strategy::registered().iter().all(|s| !s.description().is_empty()));
        let bounds: Vec<&str> = Strategy::BOUNDS.iter().map(|s| s.name()).collect();
        assert_eq!(bounds, ["perfect-comm", "no-comm"]);
        assert_eq!(Strategy::registered()[3..5], Strategy::BOUNDS);
    }

    #[test]
    fn serde_uses_the_name() {
        let yaml = serde_yaml::to_string(&vec![Strategy::Mace, Strategy::Opportunistic]).unwrap();
        assert_eq!(yaml, "- mace\n- opportunistic\n");
        let back: Vec<Strategy> = serde_yaml::from_str(&yaml).unwrap();
        assert_eq!(back, [Strategy::Mace, Strategy::Opportunistic]);
        assert!(serde_yaml::from_str::<Strategy>("greedy").is_err());
    }

    #[test]
    fn registering_checks_names() {
        fn build(_: &SimConfig, _: &GridGeometry) -> Box<dyn StrategyHooks> {
            struct Idle;
            impl StrategyHooks for Idle {}
            Box::new(Idle)
        }
        static TAKEN: StrategyInfo = StrategyInfo {
            name: "mace",
            label: "x",
            description: "x",
            records_windows: false,
            build,
        };
        static BAD: StrategyInfo = StrategyInfo {
            name: "Has Space",
            label: "x",
            description: "x",
            records_windows: false,
            build,
        };
        static SET: StrategyInfo = StrategyInfo {
            name: "paper",
            label: "x",
            description: "x",
            records_windows: false,
            build,
        };
        static OK: StrategyInfo = StrategyInfo {
            name: "unit-test-idle",
            label: "Idle",
            description: "x",
            records_windows: false,
            build,
        };
        assert_eq!(Strategy::register(&TAKEN), Err(RegisterError::Taken("mace".into())));
        assert!(matches!(Strategy::register(&BAD), Err(RegisterError::BadName(_))));
        assert!(
            matches!(Strategy::register(&SET), Err(RegisterError::BadName(_))),
            "a set name of `--strategy` is no strategy name"
        );
        let s = Strategy::register(&OK).unwrap();
        assert_eq!(Strategy::register(&OK), Ok(s), "registering again is harmless");
        assert_eq!(s.label(), "Idle");
        assert_eq!("unit-test-idle".parse::<Strategy>(), Ok(s));
        assert!(s > Strategy::Opportunistic);
        assert!(Strategy::registered().contains(&s));
    }

    #[test]
    fn a_dynamic_strategy_is_built_by_its_latest_closure() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static BUILT: AtomicUsize = AtomicUsize::new(0);
        struct Idle;
        impl StrategyHooks for Idle {}
        let count = |add: usize| -> DynamicBuild {
            Arc::new(move |_, _| {
                BUILT.fetch_add(add, Ordering::SeqCst);
                Box::new(Idle)
            })
        };
        let s = Strategy::register_dynamic("unit-test-dynamic", "Dyn", "x", count(1)).unwrap();
        assert_eq!(s.name(), "unit-test-dynamic");
        assert_eq!(s.label(), "Dyn");
        let geom = GridGeometry::new(4, 4, 1.0, [0.0, 0.0]).unwrap();
        let _ = s.build(&SimConfig::default(), &geom);
        assert_eq!(BUILT.load(Ordering::SeqCst), 1);
        let again = Strategy::register_dynamic("unit-test-dynamic", "Other", "y", count(10));
        assert_eq!(again, Ok(s), "the same name keeps its handle");
        let _ = s.build(&SimConfig::default(), &geom);
        assert_eq!(BUILT.load(Ordering::SeqCst), 11, "the new closure builds");
        assert_eq!(
            Strategy::register_dynamic("mace", "x", "x", count(0)),
            Err(RegisterError::Taken("mace".into()))
        );
        assert!(matches!(
            Strategy::register_dynamic("all", "x", "x", count(0)),
            Err(RegisterError::BadName(_))
        ));
    }
}
