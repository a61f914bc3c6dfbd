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

/// Every shipped map, in the order `mace maps` lists them: the four maps of the paper's
/// Fig. 2, made by the generators in `mace_core::mapgen` (see `maps/README.md`).
pub const SHIPPED: &[ShippedMap] = &[
    ShippedMap {
        name: "maze",
        movingai: include_str!("../../../maps/maze.map"),
        description: "250 x 250 m maze with loops, corridors 6-11 m (paper Fig. 2a)",
    },
    ShippedMap {
        name: "tunnels",
        movingai: include_str!("../../../maps/tunnels.map"),
        description: "500 x 350 m tunnel network, 4-8 m tunnels with bottlenecks (Fig. 2b)",
    },
    ShippedMap {
        name: "tunnels_modified",
        movingai: include_str!("../../../maps/tunnels_modified.map"),
        description: "the tunnels plus 5 cross-connections that create loops (Fig. 2c)",
    },
    ShippedMap {
        name: "urban",
        movingai: include_str!("../../../maps/urban.map"),
        description: "600 x 500 m city blocks, streets 8-20 m, plazas, no bottlenecks (Fig. 2d)",
    },
];

/// The map called `name` in `table`, if any.
pub fn find_in<'a>(table: &'a [ShippedMap], name: &str) -> Option<&'a ShippedMap> {
    table.iter().find(|m| m.name == name)
}

/// The map in `table` whose name is nearest to `name`, when it is near enough to be a typo:
/// the same letters in another case, or at most one edit for every three letters.
pub fn nearest_in<'a>(table: &'a [ShippedMap], name: &str) -> Option<&'a ShippedMap> {
    let name = name.to_ascii_lowercase();
    let limit = (name.chars().count() / 3).max(1);
    table
        .iter()
        .map(|m| (strsim::damerau_levenshtein(&name, m.name), m))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, m)| m)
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

    /// The committed previews are exactly what `mace map show --map NAME --png maps/NAME.png`
    /// writes; regenerate them with that command after changing a map.
    #[test]
    fn committed_previews_match_the_maps() {
        let previews: [(&str, &[u8]); 4] = [
            ("maze", include_bytes!("../../../maps/maze.png")),
            ("tunnels", include_bytes!("../../../maps/tunnels.png")),
            ("tunnels_modified", include_bytes!("../../../maps/tunnels_modified.png")),
            ("urban", include_bytes!("../../../maps/urban.png")),
        ];
        assert_eq!(previews.len(), SHIPPED.len());
        for (name, png) in previews {
            let map = find_in(SHIPPED, name).unwrap();
            let img = crate::render::truth_to_rgb(&map.parse().unwrap(), 1);
            assert!(crate::render::png_bytes(&img).unwrap() == png, "maps/{name}.png is stale");
        }
    }

    /// The embedded maps are the generators' output (the generator test checks the files
    /// byte for byte too; this ties the binary's copy to them).
    #[test]
    fn shipped_maps_are_the_generated_ones() {
        for m in SHIPPED {
            let generated = mace_core::mapgen::generate_shipped(m.name).unwrap();
            assert!(m.parse().unwrap() == generated, "{}", m.name);
        }
    }

    #[test]
    fn every_shipped_map_parses_and_has_a_plain_unique_name() {
        for (i, m) in SHIPPED.iter().enumerate() {
            let truth = m.parse().unwrap_or_else(|e| panic!("shipped map {}: {e}", m.name));
            assert!(truth.free_count() > 0, "{}", m.name);
            assert!(!m.name.is_empty() && !m.description.is_empty(), "entry {i}");
            // A name must not look like a path, or `--map NAME` would be read as a file.
            assert!(
                m.name
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '_'),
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
