//! A per-robot cache of information gains, so a frontier's gain is ray-cast again only when
//! the belief around it has changed.
//!
//! The map is divided into square tiles; each tile remembers the robot's journal length at
//! the last change inside it. A cached gain computed at journal length `L` is still exact
//! when no tile within gain range of its point changed after `L` (the gain ray cast sees
//! nothing outside that range). Lookups are by cell index in a `HashMap` that is never
//! iterated, so the cache returns exactly what a fresh ray cast would and cannot change a
//! decision.
//!
//! A miss is ray-cast on the cache's own copy of the robot's belief, kept in step by
//! [`GainCache::touch`]: by default [`BeliefBits`], the same scan and the same number as
//! [`information_gain`] on the belief, reading whole stretches of a row at a time; with a
//! coarse gain level (`gain_cell_m`, [`GainCache::new`]'s `factor` above 1) a
//! [`CoarseBelief`], whose blocks then also make the tiles and the keys (every cell of a block
//! has the block's gain). Debug builds check every miss against the reference computed from
//! the belief.

use mace_core::belief_bits::BeliefBits;
use mace_core::coarse_gain::{CoarseBelief, coarse_information_gain};
use mace_core::grid::{Belief, BeliefGrid, Cell, GridGeometry};
use mace_core::sensing::information_gain;
use mace_core::visibility::FovScratch;
use std::collections::HashMap;

const TILE: u32 = 16;
const MAX_ENTRIES: usize = 1 << 14;

/// What a miss is ray-cast on.
#[derive(Debug, Clone)]
enum Level {
    /// The belief's own cells, as bit planes: the exact gain.
    Exact(BeliefBits),
    /// Blocks of cells: the coarse gain of [`mace_core::coarse_gain`].
    Coarse(CoarseBelief),
}

/// Cached gains of one robot.
#[derive(Debug, Clone)]
pub struct GainCache {
    /// The gain's range, in cells of the map.
    range_cells: f64,
    /// Cells per block side of the level the gains are cast on (1: the map's cells).
    factor: u32,
    width: u32,
    /// The grid the tiles and keys are on: the map's, or the blocks'.
    level_geom: GridGeometry,
    tiles_w: u32,
    tiles_h: u32,
    tile_stamp: Vec<u32>,
    /// The robot's belief, for the ray casts of misses.
    level: Level,
    entries: HashMap<u32, (u32, u32)>,
    /// Gains ray-cast.
    pub computed: u64,
    /// Gains served from the cache.
    pub hits: u64,
}

impl GainCache {
    /// An empty cache for gains with a ray-cast range of `range_cells`, for a robot whose
    /// belief is still all unknown, cast on blocks of `factor × factor` cells (1: exact).
    pub fn new(geom: &GridGeometry, range_cells: f64, factor: u32) -> Self {
        let level = if factor > 1 {
            Level::Coarse(CoarseBelief::unknown(geom, factor))
        } else {
            Level::Exact(BeliefBits::unknown(geom))
        };
        let level_geom = match &level {
            Level::Exact(_) => *geom,
            Level::Coarse(c) => *c.geometry(),
        };
        let tiles_w = level_geom.width().div_ceil(TILE);
        let tiles_h = level_geom.height().div_ceil(TILE);
        Self {
            range_cells,
            factor: factor.max(1),
            width: geom.width(),
            level_geom,
            tiles_w,
            tiles_h,
            tile_stamp: vec![0; (tiles_w * tiles_h) as usize],
            level,
            entries: HashMap::new(),
            computed: 0,
            hits: 0,
        }
    }

    /// Records that cell `idx` changed to `state` when the journal reached length `stamp`.
    /// Every change of the belief must be recorded, once, or later misses would ray-cast on
    /// a stale copy.
    #[inline]
    pub fn touch(&mut self, idx: usize, stamp: u32, state: Belief) {
        let (x, y) = (idx as u32 % self.width / self.factor, idx as u32 / self.width / self.factor);
        self.tile_stamp[((y / TILE) * self.tiles_w + x / TILE) as usize] = stamp;
        match &mut self.level {
            Level::Exact(bits) => bits.set(idx, state),
            Level::Coarse(coarse) => coarse.learn(idx, state),
        }
    }

    /// The cell of the level grid holding `pos`, and its flat index there (the key).
    #[inline]
    fn level_cell(&self, pos: Cell) -> (Cell, u32) {
        let f = self.factor as i32;
        let c = Cell::new(pos.x.div_euclid(f), pos.y.div_euclid(f));
        (c, self.level_geom.idx(c) as u32)
    }

    /// The gain on `belief` computed from the belief itself: the reference the cast must
    /// equal.
    fn reference(&self, belief: &BeliefGrid, pos: Cell, fov: &mut FovScratch) -> u32 {
        if self.factor > 1 {
            coarse_information_gain(belief, self.factor, pos, self.range_cells, fov)
        } else {
            information_gain(belief, pos, self.range_cells, fov)
        }
    }

    /// The gain at `pos` for `belief`, whose journal has length `stamp`.
    ///
    /// # Complexity
    /// `O((range / 16)²)` tile checks on a hit (only tiles reaching into the range disc
    /// count); one gain ray cast on a miss.
    pub fn gain(
        &mut self,
        belief: &BeliefGrid,
        pos: Cell,
        stamp: u32,
        fov: &mut FovScratch,
    ) -> f64 {
        let (at_level, key) = self.level_cell(pos);
        if let Some(&(g, at)) = self.entries.get(&key)
            && !self.changed_since(at_level, at)
        {
            self.hits += 1;
            return f64::from(g);
        }
        let g = match &self.level {
            Level::Exact(bits) => bits.information_gain(pos, self.range_cells, fov),
            Level::Coarse(coarse) => coarse.information_gain(pos, self.range_cells, fov),
        };
        debug_assert_eq!(
            g,
            self.reference(belief, pos, fov),
            "the level must follow the belief: every change goes through touch"
        );
        self.computed += 1;
        if self.entries.len() >= MAX_ENTRIES {
            self.entries.clear();
        }
        self.entries.insert(key, (g, stamp));
        f64::from(g)
    }

    /// Records `gain` as the gain at `pos` for `belief`, whose journal has length `stamp`:
    /// for a gain computed on an identical belief (a teammate's, right after a full
    /// exchange), so that it is not ray-cast again. Debug builds check it against a fresh
    /// ray cast.
    pub fn insert(&mut self, belief: &BeliefGrid, pos: Cell, gain: f64, stamp: u32) {
        let g = gain as u32;
        debug_assert_eq!(f64::from(g), gain, "gains are whole cell counts");
        debug_assert_eq!(
            g,
            self.reference(belief, pos, &mut FovScratch::new()),
            "a gain handed over must be this belief's"
        );
        if self.entries.len() >= MAX_ENTRIES {
            self.entries.clear();
        }
        let (_, key) = self.level_cell(pos);
        self.entries.insert(key, (g, stamp));
    }

    /// Whether a tile of the level grid within the cast's range of `pos` (a cell of that
    /// grid) changed after journal length `at`.
    fn changed_since(&self, pos: Cell, at: u32) -> bool {
        let range = self.range_cells / f64::from(self.factor);
        let r = range.ceil() as i64;
        let t = i64::from(TILE);
        let tx0 = ((i64::from(pos.x) - r).max(0) / t) as u32;
        let ty0 = ((i64::from(pos.y) - r).max(0) / t) as u32;
        let tx1 = (((i64::from(pos.x) + r) / t) as u32).min(self.tiles_w - 1);
        let ty1 = (((i64::from(pos.y) + r) / t) as u32).min(self.tiles_h - 1);
        // Only tiles with a cell in range can change the gain: the ray cast visits offsets
        // with dx² + dy² ≤ range², and a tile whose nearest cell is farther holds none. The
        // square of tiles around the disc is about twice its area, so this halves the
        // changes that needlessly invalidate an entry.
        let r2 = range * range;
        let gap = |p: i64, lo: i64| (lo - p).max(p - (lo + t - 1)).max(0);
        (ty0..=ty1).any(|ty| {
            let dy = gap(i64::from(pos.y), i64::from(ty) * t);
            (tx0..=tx1).any(|tx| {
                let dx = gap(i64::from(pos.x), i64::from(tx) * t);
                ((dx * dx + dy * dy) as f64) <= r2
                    && self.tile_stamp[(ty * self.tiles_w + tx) as usize] > at
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mace_core::grid::Belief;

    #[test]
    fn cache_is_exact() {
        let geom = GridGeometry::new(64, 64, 1.0, [0.0, 0.0]).unwrap();
        let mut b = BeliefGrid::unknown(geom);
        let mut cache = GainCache::new(&geom, 10.0, 1);
        let mut fov = FovScratch::new();
        let p = Cell::new(10, 10);
        b.set(geom.idx(p), Belief::Free);
        cache.touch(geom.idx(p), 1, Belief::Free);
        let g1 = cache.gain(&b, p, 1, &mut fov);
        assert_eq!(cache.gain(&b, p, 1, &mut fov), g1);
        assert_eq!(cache.hits, 1);
        // A change far away keeps the entry; a change in range invalidates it.
        let far = geom.idx(Cell::new(60, 60));
        b.set(far, Belief::Occupied);
        cache.touch(far, 2, Belief::Occupied);
        assert_eq!(cache.gain(&b, p, 2, &mut fov), g1);
        let near = geom.idx(Cell::new(12, 10));
        b.set(near, Belief::Occupied);
        cache.touch(near, 3, Belief::Occupied);
        let g3 = cache.gain(&b, p, 3, &mut fov);
        assert_eq!(g3, f64::from(information_gain(&b, p, 10.0, &mut fov)));
        assert!(g3 < g1);
        assert_eq!(cache.computed, 2);
        // A change in a tile that overlaps the square around the range but not its disc
        // keeps the entry: tile (1, 1) spans cells 16..=31, at least 6 cells off in both
        // axes from (10, 10), and 6² + 6² > 8².
        let mut cache = GainCache::new(&geom, 8.0, 1);
        for i in [geom.idx(p), far, near] {
            cache.touch(i, 3, b.at(i));
        }
        let g = cache.gain(&b, p, 3, &mut fov);
        let corner = geom.idx(Cell::new(16, 16));
        b.set(corner, Belief::Occupied);
        cache.touch(corner, 4, Belief::Occupied);
        assert_eq!(cache.gain(&b, p, 4, &mut fov), g);
        assert_eq!(cache.hits, 1);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
        /// Whatever cells become known, in whatever order, a cached gain equals a fresh ray
        /// cast, on the map's cells or on blocks.
        #[test]
        fn cached_gains_equal_fresh_ray_casts(
            changes in proptest::collection::vec((0u32..48, 0u32..40, proptest::bool::ANY), 1..120),
            queries in proptest::collection::vec((0u32..48, 0u32..40), 1..8),
            range in 2.0f64..14.0,
            factor in 1u32..4,
        ) {
            let geom = GridGeometry::new(48, 40, 1.0, [0.0, 0.0]).unwrap();
            let mut b = BeliefGrid::unknown(geom);
            let mut cache = GainCache::new(&geom, range, factor);
            let mut fov = FovScratch::new();
            let mut stamp = 0u32;
            for (k, &(x, y, occupied)) in changes.iter().enumerate() {
                let i = geom.idx(Cell::new(x as i32, y as i32));
                if b.at(i) == Belief::Unknown {
                    b.set(i, if occupied { Belief::Occupied } else { Belief::Free });
                    stamp += 1;
                    cache.touch(i, stamp, b.at(i));
                }
                if k % 5 == 0 {
                    for &(qx, qy) in &queries {
                        let q = Cell::new(qx as i32, qy as i32);
                        let want = f64::from(if factor > 1 {
                            coarse_information_gain(&b, factor, q, range, &mut fov)
                        } else {
                            information_gain(&b, q, range, &mut fov)
                        });
                        proptest::prop_assert_eq!(cache.gain(&b, q, stamp, &mut fov), want);
                    }
                }
            }
        }
    }
}
