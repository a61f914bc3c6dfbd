//! Deterministic generators for the four shipped maps of the paper's evaluation (Fig. 2,
//! Sec. V-A): a looped maze, a tree-like tunnel network, the same tunnels with added
//! cross-connections, and an urban street grid. One cell is one metre.
//!
//! Each generator is a pure function of a parameter struct whose `Default` is the shipped
//! map; the files under `maps/` at the repository root are their output, written with
//! [`crate::formats::movingai::write`], and a test checks them byte for byte. Regenerate them
//! with
//!
//! ```text
//! MACE_BLESS_MAPS=1 cargo test -p mace-core --lib mapgen::tests::shipped_maps_match_committed_files
//! ```
//!
//! This module does not read or write files (only its tests do), and it does not compute the
//! connectivity metrics of Sec. V-D; those belong to the analysis code.
//!
//! **Determinism.** Randomness comes from [`rand_chacha::ChaCha8Rng`], whose output stream is
//! fixed by its specification. Bounded integers are drawn from its raw 32-bit outputs here
//! rather than through `rand`'s distributions, whose algorithms may change between `rand`
//! releases, and geometry is integer-only, so the same parameters give the same map on every
//! platform. Should a future `rand_chacha` change its seeding, the byte-for-byte test and a
//! test pinning the first draws fail instead of the maps changing silently.
//!
//! **Guarantees of every generated map** (see the private `raster` module): an occupied
//! border, one free component (8-connected, no corner cutting), and free space made of free
//! 3x3 blocks whose centres are one 4-connected set, so no passage is narrower than 3 cells.

mod geometry;
pub mod maze;
mod raster;
pub mod tunnels;
pub mod urban;

use crate::grid::{GridError, TruthGrid};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// Names of the shipped maps, in the paper's order. Each is also the file stem under `maps/`.
pub const SHIPPED: [&str; 4] = ["maze", "tunnels", "tunnels_modified", "urban"];

/// Builds a shipped map from its default parameters, or `None` for a name not in
/// [`SHIPPED`].
///
/// # Complexity
/// Linear in the map's cell count; each takes a few tens of milliseconds (see `maps/README.md`).
pub fn generate_shipped(name: &str) -> Option<TruthGrid> {
    // The default parameters are valid (a test checks each), so an error here cannot happen
    // for a shipped name; it is still not unwrapped.
    match name {
        "maze" => maze::generate(&maze::MazeParams::default()).ok(),
        "tunnels" => tunnels::generate(&tunnels::TunnelsParams::default()).ok(),
        "tunnels_modified" => {
            tunnels::generate_modified(&tunnels::TunnelsModifiedParams::default()).ok()
        }
        "urban" => urban::generate(&urban::UrbanParams::default()).ok(),
        _ => None,
    }
}

/// Builds the map of generator `name` (one of [`SHIPPED`]) at `width_m` x `height_m` with
/// the shipped map's parameters scaled to that area (each generator's `scaled_to`) and
/// `seed` (the shipped one when `None`); `None` for a name not in [`SHIPPED`]. At the
/// shipped size and seed it is [`generate_shipped`].
///
/// # Errors
/// As the generator's `generate`, e.g. a side outside 16..=8192.
pub fn generate_scaled(
    name: &str,
    width_m: u32,
    height_m: u32,
    seed: Option<u64>,
) -> Option<Result<TruthGrid, MapGenError>> {
    Some(match name {
        "maze" => {
            let mut p = maze::MazeParams::scaled_to(width_m, height_m);
            p.seed = seed.unwrap_or(p.seed);
            maze::generate(&p)
        }
        "tunnels" => {
            let mut p = tunnels::TunnelsParams::scaled_to(width_m, height_m);
            p.seed = seed.unwrap_or(p.seed);
            tunnels::generate(&p)
        }
        "tunnels_modified" => {
            let mut p = tunnels::TunnelsModifiedParams::scaled_to(width_m, height_m);
            p.base.seed = seed.unwrap_or(p.base.seed);
            tunnels::generate_modified(&p)
        }
        "urban" => {
            let mut p = urban::UrbanParams::scaled_to(width_m, height_m);
            p.seed = seed.unwrap_or(p.seed);
            urban::generate(&p)
        }
        _ => return None,
    })
}

/// How a generator's parameters follow the map's area: counts of features (rooms,
/// chambers, loops, connections, junction tries) grow in proportion to the area, and
/// everything that sets the local scale (passage widths, spacings, separations, wall
/// thickness, shares in percent) stays, so a larger map has more of the same structure
/// rather than larger corridors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct AreaScale {
    area: u64,
    shipped_area: u64,
}

impl AreaScale {
    /// From a `shipped` size to a `width_m` x `height_m` one.
    pub fn new(shipped: (u32, u32), width_m: u32, height_m: u32) -> Self {
        Self {
            area: u64::from(width_m) * u64::from(height_m),
            shipped_area: u64::from(shipped.0) * u64::from(shipped.1),
        }
    }

    /// `count` scaled with the area, rounded to the nearest, never below `min`; exactly
    /// `count` at the shipped area.
    pub fn count(self, count: u32, min: u32) -> u32 {
        let scaled =
            (u64::from(count) * self.area * 2 + self.shipped_area) / (2 * self.shipped_area.max(1));
        (scaled.min(u64::from(u32::MAX)) as u32).max(min)
    }
}

/// Why a map could not be generated from the given parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapGenError {
    /// A parameter is outside the range its documentation gives.
    #[error("{generator} parameter `{field}`: {reason}")]
    BadParam {
        /// Which generator (`maze`, `tunnels`, `tunnels_modified`, `urban`).
        generator: &'static str,
        /// The field at fault.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// Nothing passable was left after clean-up (every free area narrower than 3 cells).
    #[error("the generated map has no free 3x3 area")]
    Empty,
    /// The requested size is not a valid grid.
    #[error(transparent)]
    Grid(#[from] GridError),
}

/// Smallest and largest accepted map side, in cells. Below the minimum nothing fits; the
/// maximum keeps a mistyped size from allocating gigabytes.
pub(crate) const MAP_SIDE_RANGE: (u32, u32) = (16, 8192);

/// Checks that `value` lies in `lo..=hi`, naming `field` otherwise.
pub(crate) fn check_range(
    generator: &'static str,
    field: &'static str,
    value: u32,
    lo: u32,
    hi: u32,
) -> Result<(), MapGenError> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(MapGenError::BadParam {
            generator,
            field,
            reason: format!("{value} is outside {lo}..={hi}"),
        })
    }
}

/// Checks that `min <= max` for a pair of range fields.
pub(crate) fn check_order(
    generator: &'static str,
    field: &'static str,
    min: u32,
    max: u32,
) -> Result<(), MapGenError> {
    if min <= max {
        Ok(())
    } else {
        Err(MapGenError::BadParam {
            generator,
            field,
            reason: format!("minimum {min} is above maximum {max}"),
        })
    }
}

/// The generators' random source: ChaCha8 with integer helpers built only on its raw output.
#[derive(Clone, Debug)]
pub(crate) struct GenRng(ChaCha8Rng);

impl GenRng {
    /// Stream `stream` of the generator seeded with `seed`. Separate streams keep one part of
    /// a map (the added tunnel connections) from shifting the random choices of another.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self(rng)
    }

    /// A value in `0..n` (0 when `n == 0`), by the multiply-shift map of one 32-bit output.
    /// Its bias (below `n / 2^32`) is irrelevant for map sketches.
    pub fn below(&mut self, n: u32) -> u32 {
        ((u64::from(self.0.next_u32()) * u64::from(n)) >> 32) as u32
    }

    /// A value in `lo..=hi` (`lo` when `hi <= lo`).
    pub fn range(&mut self, lo: i32, hi: i32) -> i32 {
        if hi <= lo {
            return lo;
        }
        let span = (i64::from(hi) - i64::from(lo) + 1) as u32;
        lo + self.below(span) as i32
    }

    /// True with probability `percent / 100`.
    pub fn percent(&mut self, percent: u32) -> bool {
        self.below(100) < percent
    }
}

/// Integer square root (floor), for lengths of integer vectors.
pub(crate) fn isqrt(v: i64) -> i64 {
    if v <= 0 { 0 } else { v.isqrt() }
}

#[cfg(test)]
mod tests {
    use super::raster::map_stats;
    use super::*;
    use crate::formats::movingai;

    /// The committed files, compiled in so the test needs no file I/O unless blessing.
    const COMMITTED: [(&str, &str); 4] = [
        ("maze", include_str!("../../../../maps/maze.map")),
        ("tunnels", include_str!("../../../../maps/tunnels.map")),
        ("tunnels_modified", include_str!("../../../../maps/tunnels_modified.map")),
        ("urban", include_str!("../../../../maps/urban.map")),
    ];

    /// Regenerates every shipped map and compares it with the committed file byte for byte.
    /// With `MACE_BLESS_MAPS=1` it rewrites the files that differ instead (then rebuild and
    /// run again to see it pass: the old text was compiled in).
    #[test]
    fn shipped_maps_match_committed_files() {
        let bless = std::env::var("MACE_BLESS_MAPS").is_ok_and(|v| v == "1");
        for (name, committed) in COMMITTED {
            let text = movingai::write(&generate_shipped(name).unwrap());
            if text == committed {
                continue;
            }
            if bless {
                let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join(format!("../../maps/{name}.map"));
                std::fs::write(&path, &text).unwrap();
                println!("blessed {}", path.display());
                continue;
            }
            let first_diff = text.lines().zip(committed.lines()).position(|(a, b)| a != b);
            let at = match first_diff {
                Some(l) => format!("first differing line {}", l + 1),
                None => format!(
                    "{} lines vs {} committed",
                    text.lines().count(),
                    committed.lines().count()
                ),
            };
            panic!(
                "maps/{name}.map differs from its generator ({at}); if the change is intended, \
                 regenerate with MACE_BLESS_MAPS=1 cargo test -p mace-core --lib \
                 mapgen::tests::shipped_maps_match_committed_files"
            );
        }
    }

    /// `maps/README.md` states each map's free-cell count and default parameters; keep it
    /// true when the maps are regenerated.
    #[test]
    fn readme_states_counts_and_parameters() {
        let readme = include_str!("../../../../maps/README.md");
        let section = |name: &str| {
            let heading = format!("## `{name}`");
            let start = readme.find(&heading).unwrap_or_else(|| panic!("no section {heading}"));
            let rest = &readme[start + heading.len()..];
            &rest[..rest.find("\n## ").unwrap_or(rest.len())]
        };
        for name in SHIPPED {
            let free = generate_shipped(name).unwrap().free_count();
            let row = format!("| free cells | {free} (");
            assert!(section(name).contains(&row), "{name}: README lacks {row}");
        }
        let params = [
            ("maze", serde_json::to_value(maze::MazeParams::default())),
            ("tunnels", serde_json::to_value(tunnels::TunnelsParams::default())),
            ("tunnels_modified", serde_json::to_value(tunnels::TunnelsModifiedParams::default())),
            ("urban", serde_json::to_value(urban::UrbanParams::default())),
        ];
        for (name, value) in params {
            let value = value.unwrap();
            for (field, v) in value.as_object().unwrap() {
                if v.is_object() {
                    continue; // `base`: the previous section's table.
                }
                let row = format!("| `{field}` | {v} |");
                assert!(section(name).contains(&row), "{name}: README lacks {row}");
            }
        }
    }

    /// Issue 14: every generator works from a sixteenth to four times its shipped area (and
    /// at other aspect ratios), with the guarantees of every map, and its scaled parameters
    /// are its defaults at the shipped size.
    #[test]
    fn every_generator_works_at_other_sizes() {
        let shipped = [(250, 250), (500, 350), (500, 350), (600, 500)];
        for (name, (w, h)) in SHIPPED.into_iter().zip(shipped) {
            let at = |w: u32, h: u32| generate_scaled(name, w, h, None).unwrap();
            assert!(at(w, h).unwrap() == generate_shipped(name).unwrap(), "{name}");
            // Area factors 1/16, 1/4, 1/2, 2 and 4 at the shipped shape (sides 25 %, 50 %,
            // 71 %, 141 %, 200 %), then two other shapes.
            let mut sizes: Vec<(u32, u32)> =
                [25, 50, 71, 141, 200].iter().map(|&pc| (w * pc / 100, h * pc / 100)).collect();
            sizes.extend([(w / 3, h), (w, h / 4)]);
            if name == "tunnels_modified" {
                sizes.extend([(150, 110), (182, 118)]); // refused before (issue 14)
            }
            for (sw, sh) in sizes {
                let g = at(sw, sh).unwrap_or_else(|e| panic!("{name} {sw} x {sh}: {e}"));
                assert_eq!((g.width(), g.height()), (sw, sh));
                let s = map_stats(&g);
                assert!(s.closed_border && s.three_wide, "{name} {sw} x {sh}");
                assert_eq!(s.free_components, 1, "{name} {sw} x {sh}");
                let share = g.free_count() * 100 / g.len();
                assert!((5..=80).contains(&share), "{name} {sw} x {sh}: {share} % free");
            }
        }
        // Counts follow the area: four times the area, about four times the connections.
        let big = tunnels::TunnelsModifiedParams::scaled_to(1000, 700);
        assert_eq!(big.connection_count, 20);
        let small = tunnels::TunnelsModifiedParams::scaled_to(150, 110);
        assert_eq!((small.connection_count, small.base.chamber_count), (1, 0));
        assert_eq!(maze::MazeParams::scaled_to(500, 500).room_count, 12);
        assert!(generate_scaled("atlantis", 100, 100, None).is_none());
        assert!(generate_scaled("maze", 8, 100, None).unwrap().is_err(), "a side below 16");
    }

    #[test]
    fn area_scale_is_exact_at_the_shipped_size() {
        let k = AreaScale::new((500, 350), 500, 350);
        assert_eq!((k.count(5, 0), k.count(3000, 100)), (5, 3000));
        let quarter = AreaScale::new((500, 350), 250, 175);
        assert_eq!((quarter.count(5, 0), quarter.count(2, 0)), (1, 1));
        assert_eq!(quarter.count(1, 3), 3, "the minimum holds");
    }

    #[test]
    fn unknown_name_is_none() {
        assert!(generate_shipped("london").is_none());
        assert_eq!(SHIPPED.map(|n| generate_shipped(n).is_some()), [true; 4]);
    }

    #[test]
    fn shipped_sizes_and_invariants() {
        let sizes = [(250, 250), (500, 350), (500, 350), (600, 500)];
        for (name, (w, h)) in SHIPPED.into_iter().zip(sizes) {
            let g = generate_shipped(name).unwrap();
            assert_eq!((g.width(), g.height()), (w, h), "{name}");
            assert_eq!(g.geometry().resolution_m(), 1.0);
            let s = map_stats(&g);
            assert!(s.closed_border, "{name}: border");
            assert_eq!(s.free_components, 1, "{name}: components");
            assert!(s.three_wide, "{name}: passages narrower than 3 cells");
            // The weaker form the brief states: every free cell lies in a free 3x3 block.
            let core = raster::cores(w as i32, h as i32, &raster::free_mask(&g));
            let wi = w as usize;
            for i in (0..g.len()).filter(|&i| g.at(i) == crate::grid::Truth::Free) {
                let (x, y) = ((i % wi) as i64, (i / wi) as i64);
                let in_block = (-1..=1).any(|dy| {
                    (-1..=1).any(|dx| {
                        let (cx, cy) = (x + dx, y + dy);
                        cx >= 0 && cy >= 0 && core[(cy * w as i64 + cx) as usize]
                    })
                });
                assert!(in_block, "{name}: free cell {i} in no free 3x3 block");
            }
        }
    }

    #[test]
    fn rng_is_portable_and_bounded() {
        // ChaCha8's stream is fixed by its specification; pin the first draws so a change in
        // the helpers (or the crate) cannot pass silently.
        let mut r = GenRng::new(7, 0);
        let draws: Vec<u32> = (0..6).map(|_| r.below(1000)).collect();
        assert_eq!(draws, [140, 157, 182, 167, 270, 704]);
        let mut again = GenRng::new(7, 0);
        assert_eq!(draws, (0..6).map(|_| again.below(1000)).collect::<Vec<_>>());
        let mut other_stream = GenRng::new(7, 1);
        assert_ne!(draws, (0..6).map(|_| other_stream.below(1000)).collect::<Vec<_>>());
        assert!((0..1000).all(|_| (-3..=4).contains(&r.range(-3, 4))));
        assert_eq!(r.range(5, 5), 5);
        assert_eq!(r.below(0), 0);
    }
}
