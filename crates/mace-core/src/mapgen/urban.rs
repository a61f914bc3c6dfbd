//! The `urban` map: city blocks between streets of varied width (paper Fig. 2d, 600 m x 500 m).
//!
//! The street plan is a **jittered grid**: junctions on a square lattice, each moved by a
//! random offset, joined to their four lattice neighbours by streets that also bend at their
//! middle. Streets therefore change direction every half block, as in an old European city
//! centre (the paper's map is of London), so a line of sight runs along a street for one or
//! two half-blocks and is then cut by a building corner: sight lines are long only along
//! streets, and never across the map. That, with its size, is what makes the paper's urban
//! map the worst for chance encounters. Each street segment gets its own width class (lane,
//! street or boulevard); a few segments are left out so that two blocks merge. The blocks
//! between streets are buildings; some are split by an alley, some are open plazas with a
//! monument in the middle.
//!
//! The topology is that of a grid: four-way junctions, parallel routes everywhere and no
//! bottleneck corridor. The lattice extends past the map edge, so the map is a cut-out of a
//! larger city. It does not model building interiors or courtyards (they would be
//! unreachable), nor long straight avenues (they would give sight lines across the map).

use super::raster::{Brush, Canvas, Rect};
use super::{GenRng, MAP_SIDE_RANGE, MapGenError, check_order, check_range, isqrt};
use crate::grid::{Cell, TruthGrid};
use serde::{Deserialize, Serialize};

const NAME: &str = "urban";

/// Parameters of the urban generator. `Default` is the shipped `urban` map.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UrbanParams {
    /// Seed of the ChaCha8 random stream. Default 600.
    pub seed: u64,
    /// Map width in cells (= metres), 16..=8192. Default 600.
    pub width_m: u32,
    /// Map height in cells (= metres), 16..=8192. Default 500.
    pub height_m: u32,
    /// Lattice pitch of the junctions (street centre line to centre line before jitter),
    /// metres, at least 20. Default 50.
    pub junction_spacing_m: u32,
    /// Each junction moves by up to this many metres in x and in y, at most a third of the
    /// spacing. Default 16.
    pub junction_jitter_m: u32,
    /// Each street bends at its middle: the middle point moves sideways by up to this many
    /// metres, at most a quarter of the spacing. Default 12.
    pub street_kink_m: u32,
    /// Narrowest ordinary street, metres, at least 3. Default 8.
    pub street_width_min_m: u32,
    /// Widest ordinary street, metres. Default 13.
    pub street_width_max_m: u32,
    /// Share of the street segments (junction to junction) that are narrow lanes, percent.
    /// Default 25.
    pub lane_percent: u32,
    /// Narrowest lane, metres, at least 3. Default 8.
    pub lane_width_min_m: u32,
    /// Widest lane, metres. Default 9.
    pub lane_width_max_m: u32,
    /// Share of the street segments that are boulevards, percent (lane + boulevard ≤ 100).
    /// Default 5.
    pub boulevard_percent: u32,
    /// Narrowest boulevard, metres. Default 16.
    pub boulevard_width_min_m: u32,
    /// Widest boulevard, metres. Default 20.
    pub boulevard_width_max_m: u32,
    /// Share of the street segments left out (the blocks on both sides merge), percent,
    /// 0..=30. Default 7.
    pub removed_street_percent: u32,
    /// Share of the blocks that are open plazas, percent. Default 4.
    pub plaza_percent: u32,
    /// Side of a plaza's monument, smallest, metres; 0 = no monuments. Default 8.
    pub monument_side_min_m: u32,
    /// Side of a plaza's monument, largest, metres, at most a quarter of the spacing.
    /// Default 12.
    pub monument_side_max_m: u32,
    /// Share of the blocks cut in two by an alley, percent (plaza + alley ≤ 100). Default 30.
    pub alley_percent: u32,
    /// Narrowest alley, metres, at least 3. Default 4.
    pub alley_width_min_m: u32,
    /// Widest alley, metres. Default 6.
    pub alley_width_max_m: u32,
}

impl Default for UrbanParams {
    fn default() -> Self {
        Self {
            seed: 600,
            width_m: 600,
            height_m: 500,
            junction_spacing_m: 50,
            junction_jitter_m: 16,
            street_kink_m: 12,
            street_width_min_m: 8,
            street_width_max_m: 13,
            lane_percent: 25,
            lane_width_min_m: 8,
            lane_width_max_m: 9,
            boulevard_percent: 5,
            boulevard_width_min_m: 16,
            boulevard_width_max_m: 20,
            removed_street_percent: 7,
            plaza_percent: 4,
            monument_side_min_m: 8,
            monument_side_max_m: 12,
            alley_percent: 30,
            alley_width_min_m: 4,
            alley_width_max_m: 6,
        }
    }
}

impl UrbanParams {
    /// The shipped city's parameters for a `width_m` x `height_m` map. Every feature is a
    /// share of the street segments or blocks, and blocks have a fixed pitch, so only the
    /// size changes: a larger map has more blocks of the same kind. The shipped size gives
    /// [`Default`].
    pub fn scaled_to(width_m: u32, height_m: u32) -> Self {
        Self { width_m, height_m, ..Self::default() }
    }

    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`MapGenError::BadParam`] naming the first field at fault.
    pub fn validate(&self) -> Result<(), MapGenError> {
        let (lo, hi) = MAP_SIDE_RANGE;
        check_range(NAME, "width_m", self.width_m, lo, hi)?;
        check_range(NAME, "height_m", self.height_m, lo, hi)?;
        check_range(NAME, "junction_spacing_m", self.junction_spacing_m, 20, hi)?;
        let s = self.junction_spacing_m;
        check_range(NAME, "junction_jitter_m", self.junction_jitter_m, 0, s / 3)?;
        check_range(NAME, "street_kink_m", self.street_kink_m, 0, s / 4)?;
        for (field, min, max) in [
            ("street_width_max_m", self.street_width_min_m, self.street_width_max_m),
            ("lane_width_max_m", self.lane_width_min_m, self.lane_width_max_m),
            ("boulevard_width_max_m", self.boulevard_width_min_m, self.boulevard_width_max_m),
            ("monument_side_max_m", self.monument_side_min_m, self.monument_side_max_m),
            ("alley_width_max_m", self.alley_width_min_m, self.alley_width_max_m),
        ] {
            check_order(NAME, field, min, max)?;
        }
        check_range(NAME, "street_width_min_m", self.street_width_min_m, 3, hi)?;
        check_range(NAME, "lane_width_min_m", self.lane_width_min_m, 3, hi)?;
        check_range(NAME, "boulevard_width_min_m", self.boulevard_width_min_m, 3, hi)?;
        check_range(NAME, "alley_width_min_m", self.alley_width_min_m, 3, hi)?;
        check_range(NAME, "lane_percent", self.lane_percent, 0, 100)?;
        check_range(NAME, "boulevard_percent", self.boulevard_percent, 0, 100 - self.lane_percent)?;
        check_range(NAME, "removed_street_percent", self.removed_street_percent, 0, 30)?;
        check_range(NAME, "plaza_percent", self.plaza_percent, 0, 100)?;
        check_range(NAME, "alley_percent", self.alley_percent, 0, 100 - self.plaza_percent)?;
        check_range(NAME, "monument_side_max_m", self.monument_side_max_m, 0, s / 4)?;
        Ok(())
    }
}

/// Generates the city.
///
/// # Errors
/// [`MapGenError::BadParam`] for parameters outside their documented ranges;
/// [`MapGenError::Empty`] if no area at least 3 cells wide survives the clean-up.
///
/// # Complexity
/// `O(width · height)` time and memory (each street and block is drawn once).
pub fn generate(p: &UrbanParams) -> Result<TruthGrid, MapGenError> {
    p.validate()?;
    let mut rng = GenRng::new(p.seed, 0);
    let s = p.junction_spacing_m as i32;
    let jit = p.junction_jitter_m as i32;
    // Lattice lines from half a pitch outside the map to half a pitch beyond it, so streets
    // and blocks run off every edge.
    let nx = (p.width_m as i32 + s - 1) / s + 2;
    let ny = (p.height_m as i32 + s - 1) / s + 2;
    let (ox, oy) = (-s / 2, -s / 2);
    let mut junction = Vec::with_capacity((nx * ny) as usize);
    for j in 0..ny {
        for i in 0..nx {
            let dx = rng.range(-jit, jit);
            let dy = rng.range(-jit, jit);
            junction.push(Cell::new(ox + i * s + dx, oy + j * s + dy));
        }
    }
    let at = |i: i32, j: i32| junction[(j * nx + i) as usize];

    // Street segments: east from each junction (`seg_e`) and south (`seg_s`), row-major.
    // Each has a middle point moved sideways and a width, or none when it is left out.
    let kink = p.street_kink_m as i32;
    let segment = |rng: &mut GenRng, a: Cell, b: Cell| {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len = isqrt(a.dist2_cells(b)).max(1) as i32;
        let side = rng.range(-kink, kink);
        // (-dy, dx) / len is the unit normal; integer division rounds towards zero.
        let mid = Cell::new((a.x + b.x) / 2 - dy * side / len, (a.y + b.y) / 2 + dx * side / len);
        let width = if rng.percent(p.removed_street_percent) {
            None
        } else {
            let class = rng.below(100);
            let (lo, hi) = if class < p.lane_percent {
                (p.lane_width_min_m, p.lane_width_max_m)
            } else if class < p.lane_percent + p.boulevard_percent {
                (p.boulevard_width_min_m, p.boulevard_width_max_m)
            } else {
                (p.street_width_min_m, p.street_width_max_m)
            };
            Some(rng.range(lo as i32, hi as i32))
        };
        (a, mid, b, width)
    };
    let mut seg_e = Vec::with_capacity((nx * ny) as usize);
    let mut seg_s = Vec::with_capacity((nx * ny) as usize);
    for j in 0..ny {
        for i in 0..nx {
            // The last column's east and the last row's south segments are never drawn
            // (they would be degenerate); they are kept so that indices line up.
            seg_e.push(segment(&mut rng, at(i, j), at((i + 1).min(nx - 1), j)));
            seg_s.push(segment(&mut rng, at(i, j), at(i, (j + 1).min(ny - 1))));
        }
    }
    let mut canvas = Canvas::new(p.width_m, p.height_m);
    for &(a, mid, b, width) in seg_e.iter().chain(&seg_s) {
        if let (Some(w), false) = (width, a == b) {
            canvas.carve_polyline(&[a, mid, b], &Brush::disc(w as u32));
        }
    }

    // Blocks: the octagon of four junctions and the four street middles between them,
    // corners in order round the block.
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let k = |i: i32, j: i32| (j * nx + i) as usize;
            let (top, bottom) = (seg_e[k(i, j)].1, seg_e[k(i, j + 1)].1);
            let (left, right) = (seg_s[k(i, j)].1, seg_s[k(i + 1, j)].1);
            let corners =
                [at(i, j), top, at(i + 1, j), right, at(i + 1, j + 1), bottom, at(i, j + 1), left];
            let roll = rng.below(100);
            if roll < p.plaza_percent {
                fill_polygon(&mut canvas, &corners);
                if p.monument_side_max_m > 0 {
                    let side =
                        rng.range(p.monument_side_min_m as i32, p.monument_side_max_m as i32);
                    let (cx, cy) = ((left.x + right.x) / 2, (top.y + bottom.y) / 2);
                    let (x0, y0) = (cx - side / 2, cy - side / 2);
                    canvas.fill_rect(Rect::new(x0, y0, x0 + side, y0 + side), false);
                }
            } else if roll < p.plaza_percent + p.alley_percent {
                // Across the block, from the middle of one street to the middle of the
                // opposite one.
                let (from, to) = if rng.percent(50) { (top, bottom) } else { (left, right) };
                let width = rng.range(p.alley_width_min_m as i32, p.alley_width_max_m as i32);
                canvas.carve_segment(from, to, &Brush::disc(width as u32));
            }
        }
    }
    // Slivers of wall left where streets meet at sharp angles are debris, not buildings.
    // Islands below the smallest monument's area go (but never more than 64 cells).
    let debris_cells = (p.monument_side_min_m.pow(2) as usize).clamp(16, 64);
    canvas.finish(1, debris_cells)
}

/// Frees every cell whose centre lies inside the simple polygon `corners` (vertices on cell
/// centres), by the crossing-number rule. Coordinates are scaled by 4 and the test point
/// sits a quarter cell below the cell centre, so it never lies on a vertex's row and the
/// test is exact with no special cases.
fn fill_polygon(canvas: &mut Canvas, corners: &[Cell]) {
    let x_lo = corners.iter().map(|c| c.x).min().unwrap_or(0);
    let x_hi = corners.iter().map(|c| c.x).max().unwrap_or(-1);
    let y_lo = corners.iter().map(|c| c.y).min().unwrap_or(0);
    let y_hi = corners.iter().map(|c| c.y).max().unwrap_or(-1);
    let v: Vec<(i64, i64)> =
        corners.iter().map(|c| (4 * i64::from(c.x) + 2, 4 * i64::from(c.y) + 2)).collect();
    for y in y_lo..=y_hi {
        let py = 4 * i64::from(y) + 3;
        for x in x_lo..=x_hi {
            let px = 4 * i64::from(x) + 2;
            let mut inside = false;
            for k in 0..v.len() {
                let ((ax, ay), (bx, by)) = (v[k], v[(k + 1) % v.len()]);
                if (ay > py) != (by > py) {
                    // Whether the point is left of the edge's crossing at height py, without
                    // dividing: px < ax + (bx - ax)(py - ay)/(by - ay).
                    let lhs = (px - ax) * (by - ay);
                    let rhs = (bx - ax) * (py - ay);
                    if (by > ay && lhs < rhs) || (by < ay && lhs > rhs) {
                        inside = !inside;
                    }
                }
            }
            if inside {
                canvas.set(Cell::new(x, y), true);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::raster::map_stats;
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn polygon_fill_covers_the_inside() {
        let mut c = Canvas::new(12, 12);
        let quad = [Cell::new(2, 2), Cell::new(8, 2), Cell::new(8, 6), Cell::new(2, 6)];
        fill_polygon(&mut c, &quad);
        // Vertices are cell centres; the test point sits a quarter cell below each centre,
        // so the rows and columns of the first vertex are in, those of the third are out.
        for y in 0..12 {
            for x in 0..12 {
                let want = (2..8).contains(&x) && (2..6).contains(&y);
                assert_eq!(c.is_free(Cell::new(x, y)), want, "({x}, {y})");
            }
        }
        // A diamond: its corners' neighbours outside, its centre inside.
        let mut c = Canvas::new(12, 12);
        fill_polygon(
            &mut c,
            &[Cell::new(5, 0), Cell::new(10, 5), Cell::new(5, 10), Cell::new(0, 5)],
        );
        assert!(c.is_free(Cell::new(5, 5)) && c.is_free(Cell::new(2, 5)));
        assert!(!c.is_free(Cell::new(1, 1)) && !c.is_free(Cell::new(9, 9)));
    }

    #[test]
    fn shipped_city_has_many_blocks() {
        let g = generate(&UrbanParams::default()).unwrap();
        let s = map_stats(&g);
        let frac = s.free_cells * 100 / g.len();
        assert!((35..=55).contains(&frac), "free share {frac} %");
        // Every building not on the map edge is a loop of the street network.
        assert!(s.loops >= 40, "{} loops", s.loops);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4))]
        #[test]
        fn any_seed_gives_a_valid_city(seed in any::<u64>()) {
            let p = UrbanParams { seed, width_m: 240, height_m: 200, ..Default::default() };
            let s = map_stats(&generate(&p).unwrap());
            prop_assert!(s.closed_border && s.three_wide);
            prop_assert_eq!(s.free_components, 1);
        }
    }

    #[test]
    fn bad_params_name_the_field() {
        let field_of = |p: UrbanParams| match generate(&p) {
            Err(MapGenError::BadParam { field, .. }) => field,
            other => panic!("expected a bad parameter, got {:?}", other.map(|g| g.free_count())),
        };
        assert_eq!(
            field_of(UrbanParams { alley_percent: 99, ..Default::default() }),
            "alley_percent"
        );
        let jitter = UrbanParams { junction_jitter_m: 30, ..Default::default() };
        assert_eq!(field_of(jitter), "junction_jitter_m");
    }
}
