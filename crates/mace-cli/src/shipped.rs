//! The registry of maps embedded in the binary, so `--map NAME` works without any file. The
//! maps are stored as MovingAI `.map` text (1 m per cell) and parsed on use; this module only
//! lists and finds them.

use mace_core::TruthGrid;
use mace_core::formats::{FormatError, movingai};

/// One embedded map.
#[derive(Debug, Clone, Copy)]
pub struct ShippedMap {
    /// The name `--map` accepts: lower case, no extension or path separator.
    pub name: &'static str,
    /// The map as MovingAI `.map` text.
    pub movingai: &'static str,
    /// One line saying what the map is and where it comes from.
    pub description: &'static str,
}

impl ShippedMap {
    /// Parses the embedded text.
    ///
    /// # Errors
    /// Only if the embedded file is malformed, which the tests rule out for every entry.
    pub fn parse(&self) -> Result<TruthGrid, FormatError> {
        movingai::parse(self.movingai)
    }
}

/// Every shipped map, in the order `mace maps` lists them. Entries are added as
/// `ShippedMap { name: "maze", movingai: include_str!("../../../maps/maze.map"), description: "…" }`.
pub const SHIPPED: &[ShippedMap] = &[];

/// The map called `name` in `table`, if any.
pub fn find_in<'a>(table: &'a [ShippedMap], name: &str) -> Option<&'a ShippedMap> {
    table.iter().find(|m| m.name == name)
}

/// The names in `table`, comma-separated, or `none` for an empty table.
pub fn names_in(table: &[ShippedMap]) -> String {
    if table.is_empty() {
        return "none".to_string();
    }
    table.iter().map(|m| m.name).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_map_parses_and_has_a_plain_unique_name() {
        for (i, m) in SHIPPED.iter().enumerate() {
            let truth = m.parse().unwrap_or_else(|e| panic!("shipped map {}: {e}", m.name));
            assert!(truth.free_count() > 0, "{}", m.name);
            assert!(!m.name.is_empty() && !m.description.is_empty(), "entry {i}");
            // A name must not look like a path, or `--map NAME` would be read as a file.
            assert!(
                m.name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
                "{}",
                m.name
            );
            assert!(SHIPPED[..i].iter().all(|o| o.name != m.name), "duplicate {}", m.name);
        }
    }

    #[test]
    fn lookup_and_names() {
        let table = [
            ShippedMap { name: "a", movingai: "", description: "first" },
            ShippedMap { name: "b", movingai: "", description: "second" },
        ];
        assert_eq!(find_in(&table, "b").map(|m| m.description), Some("second"));
        assert!(find_in(&table, "c").is_none());
        assert_eq!(names_in(&table), "a, b");
        assert_eq!(names_in(&[]), "none");
    }
}
