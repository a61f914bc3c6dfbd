//! The `maze` map: a compact maze with loops (paper Fig. 2a, 250 m x 250 m).
//!
//! A grid of corridor cells whose columns and rows have individually drawn widths, separated
//! by walls of drawn thickness. A randomised depth-first search opens a spanning tree of
//! passages (a perfect maze), then a share of the remaining walls is opened to make loops,
//! and a few 2 x 2 blocks of cells become open rooms. The loops are what give the maze its
//! low current-flow betweenness: at most junctions more than one way leads on.
//!
//! It does not try to reproduce the exact maze of the paper's source (that file is not
//! public); it reproduces its scale and its structure.

use super::raster::{Canvas, Rect};
use super::{GenRng, MAP_SIDE_RANGE, MapGenError, check_order, check_range};
use crate::grid::TruthGrid;
use serde::{Deserialize, Serialize};

const NAME: &str = "maze";

/// Parameters of the maze generator. `Default` is the shipped `maze` map.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeParams {
    /// Seed of the ChaCha8 random stream. Default 2025.
    pub seed: u64,
    /// Map width in cells (= metres), 16..=8192. Default 250.
    pub width_m: u32,
    /// Map height in cells (= metres), 16..=8192. Default 250.
    pub height_m: u32,
    /// Narrowest corridor, metres, at least 3. Each column and each row of maze cells gets
    /// its own width in `corridor_width_min_m..=corridor_width_max_m`. Default 6.
    pub corridor_width_min_m: u32,
    /// Widest corridor, metres. Default 11.
    pub corridor_width_max_m: u32,
    /// Thinnest wall between corridors, metres, at least 1 (also the outer wall). Default 6.
    pub wall_thickness_min_m: u32,
    /// Thickest wall between corridors, metres. Default 10.
    pub wall_thickness_max_m: u32,
    /// Share of the walls left closed by the spanning tree that are opened to make loops,
    /// percent, 0..=100 (0 = a perfect maze). Default 22.
    pub loop_percent: u32,
    /// Number of open rooms, each the size of 2 x 2 maze cells with the walls and the pillar
    /// between them removed. Rooms that would overlap are skipped. Default 3.
    pub room_count: u32,
}

impl Default for MazeParams {
    fn default() -> Self {
        Self {
            seed: 2025,
            width_m: 250,
            height_m: 250,
            corridor_width_min_m: 6,
            corridor_width_max_m: 11,
            wall_thickness_min_m: 6,
            wall_thickness_max_m: 10,
            loop_percent: 22,
            room_count: 3,
        }
    }
}

impl MazeParams {
    /// The shipped maze's parameters for a `width_m` x `height_m` map: the room count
    /// scales with the area ([`super::AreaScale`]); corridor and wall widths and the loop
    /// share stay. The shipped size gives [`Default`].
    pub fn scaled_to(width_m: u32, height_m: u32) -> Self {
        let d = Self::default();
        let k = super::AreaScale::new((d.width_m, d.height_m), width_m, height_m);
        Self { width_m, height_m, room_count: k.count(d.room_count, 0), ..d }
    }

    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`MapGenError::BadParam`] naming the first field at fault.
    pub fn validate(&self) -> Result<(), MapGenError> {
        let (lo, hi) = MAP_SIDE_RANGE;
        check_range(NAME, "width_m", self.width_m, lo, hi)?;
        check_range(NAME, "height_m", self.height_m, lo, hi)?;
        check_range(NAME, "corridor_width_min_m", self.corridor_width_min_m, 3, 1000)?;
        check_order(
            NAME,
            "corridor_width_max_m",
            self.corridor_width_min_m,
            self.corridor_width_max_m,
        )?;
        check_range(NAME, "wall_thickness_min_m", self.wall_thickness_min_m, 1, 1000)?;
        check_order(
            NAME,
            "wall_thickness_max_m",
            self.wall_thickness_min_m,
            self.wall_thickness_max_m,
        )?;
        check_range(NAME, "loop_percent", self.loop_percent, 0, 100)?;
        check_range(NAME, "room_count", self.room_count, 0, 10_000)?;
        let need = self.corridor_width_min_m + 2 * self.wall_thickness_min_m;
        for (field, side) in [("width_m", self.width_m), ("height_m", self.height_m)] {
            if side < need {
                return Err(MapGenError::BadParam {
                    generator: NAME,
                    field,
                    reason: format!(
                        "{side} m cannot hold one corridor between two walls ({need} m)"
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Generates the maze.
///
/// # Errors
/// [`MapGenError::BadParam`] for parameters outside their documented ranges;
/// [`MapGenError::Empty`] if no area at least 3 cells wide survives the clean-up.
///
/// # Complexity
/// `O(width · height)` time and memory.
pub fn generate(p: &MazeParams) -> Result<TruthGrid, MapGenError> {
    p.validate()?;
    let mut rng = GenRng::new(p.seed, 0);
    let spans = |rng: &mut GenRng, total: u32| {
        partition(
            rng,
            total,
            (p.corridor_width_min_m, p.corridor_width_max_m),
            (p.wall_thickness_min_m, p.wall_thickness_max_m),
        )
    };
    let cols = spans(&mut rng, p.width_m);
    let rows = spans(&mut rng, p.height_m);
    let (nx, ny) = (cols.len(), rows.len());
    let cell = |i: usize, j: usize| j * nx + i;

    // Passages: `open_e[c]` joins cell c to its east neighbour, `open_s[c]` to its south one.
    let mut open_e = vec![false; nx * ny];
    let mut open_s = vec![false; nx * ny];

    // Randomised depth-first search (the "recursive backtracker") from a random cell, with an
    // explicit stack. It makes long winding corridors with few branches, which the loops
    // below then cut through.
    let mut visited = vec![false; nx * ny];
    let start = rng.below((nx * ny) as u32) as usize;
    visited[start] = true;
    let mut stack = vec![start];
    let mut options = Vec::with_capacity(4);
    while let Some(&c) = stack.last() {
        let (i, j) = (c % nx, c / nx);
        // Each option is (neighbour, which passage flag, index of that flag).
        options.clear();
        if i + 1 < nx && !visited[cell(i + 1, j)] {
            options.push((cell(i + 1, j), true, c));
        }
        if j + 1 < ny && !visited[cell(i, j + 1)] {
            options.push((cell(i, j + 1), false, c));
        }
        if i > 0 && !visited[cell(i - 1, j)] {
            options.push((cell(i - 1, j), true, cell(i - 1, j)));
        }
        if j > 0 && !visited[cell(i, j - 1)] {
            options.push((cell(i, j - 1), false, cell(i, j - 1)));
        }
        if options.is_empty() {
            stack.pop();
            continue;
        }
        let (n, east, flag) = options[rng.below(options.len() as u32) as usize];
        if east {
            open_e[flag] = true;
        } else {
            open_s[flag] = true;
        }
        visited[n] = true;
        stack.push(n);
    }

    // Loops: every wall the tree left closed opens with probability `loop_percent`, visited
    // in a fixed order so the draws line up with the walls.
    for c in 0..nx * ny {
        let (i, j) = (c % nx, c / nx);
        if i + 1 < nx && !open_e[c] && rng.percent(p.loop_percent) {
            open_e[c] = true;
        }
        if j + 1 < ny && !open_s[c] && rng.percent(p.loop_percent) {
            open_s[c] = true;
        }
    }

    // Rooms: a 2 x 2 block of cells opened completely. A few tries each; overlaps are skipped.
    let mut in_room = vec![false; nx * ny];
    let mut rooms = Vec::new();
    if nx >= 2 && ny >= 2 {
        for _ in 0..p.room_count {
            for _try in 0..16 {
                let i = rng.below(nx as u32 - 1) as usize;
                let j = rng.below(ny as u32 - 1) as usize;
                let block = [cell(i, j), cell(i + 1, j), cell(i, j + 1), cell(i + 1, j + 1)];
                if block.iter().any(|&b| in_room[b]) {
                    continue;
                }
                block.iter().for_each(|&b| in_room[b] = true);
                rooms.push((i, j));
                break;
            }
        }
    }

    let mut canvas = Canvas::new(p.width_m, p.height_m);
    for j in 0..ny {
        for i in 0..nx {
            let c = cell(i, j);
            let (x0, x1) = cols[i];
            let (y0, y1) = rows[j];
            canvas.fill_rect(Rect::new(x0, y0, x1, y1), true);
            if open_e[c] {
                canvas.fill_rect(Rect::new(x1, y0, cols[i + 1].0, y1), true);
            }
            if open_s[c] {
                canvas.fill_rect(Rect::new(x0, y1, x1, rows[j + 1].0), true);
            }
        }
    }
    for (i, j) in rooms {
        canvas.fill_rect(Rect::new(cols[i].0, rows[j].0, cols[i + 1].1, rows[j + 1].1), true);
    }
    canvas.finish(1, 0)
}

/// Splits `0..total` into alternating walls and corridors, wall first and last: returns the
/// corridors as `start..end` spans. Corridor widths are drawn from `span`, walls from `gap`;
/// the count is the one whose mean widths fill `total`, and single metres are then added or
/// taken at random elements (within their ranges) until the sum is exact. What no element can
/// absorb goes to the two outer walls.
fn partition(rng: &mut GenRng, total: u32, span: (u32, u32), gap: (u32, u32)) -> Vec<(i32, i32)> {
    let total = i64::from(total);
    let mean = |r: (u32, u32)| i64::from(r.0 + r.1) / 2;
    let (span_mean, gap_mean) = (mean(span), mean(gap));
    let n = ((total - gap_mean) / (span_mean + gap_mean)).max(1);
    // `validate` guarantees one corridor fits at minimum widths; make sure `n` of them do.
    let min_len = |n: i64| n * i64::from(span.0) + (n + 1) * i64::from(gap.0);
    let n = (1..=n).rev().find(|&k| min_len(k) <= total).unwrap_or(1);

    // Elements alternate gap, span, gap, …, gap; even indices are gaps.
    let bounds = |k: usize| if k.is_multiple_of(2) { gap } else { span };
    let mut elems: Vec<i64> = (0..2 * n as usize + 1)
        .map(|k| {
            let (lo, hi) = bounds(k);
            i64::from(rng.range(lo as i32, hi as i32))
        })
        .collect();
    let mut diff = total - elems.iter().sum::<i64>();
    let mut movable = Vec::with_capacity(elems.len());
    while diff != 0 {
        movable.clear();
        movable.extend((0..elems.len()).filter(|&k| {
            let (lo, hi) = bounds(k);
            if diff > 0 { elems[k] < i64::from(hi) } else { elems[k] > i64::from(lo) }
        }));
        if movable.is_empty() {
            break;
        }
        let k = movable[rng.below(movable.len() as u32) as usize];
        elems[k] += diff.signum();
        diff -= diff.signum();
    }
    // Only a surplus of space can be left (the minimum fits); split it over the outer walls.
    let last = elems.len() - 1;
    elems[0] += diff / 2;
    elems[last] += diff - diff / 2;

    let mut out = Vec::with_capacity(n as usize);
    let mut pos = 0i64;
    for (k, &e) in elems.iter().enumerate() {
        if k % 2 == 1 {
            out.push((pos as i32, (pos + e) as i32));
        }
        pos += e;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::raster::map_stats;
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn partition_fills_exactly_within_bounds() {
        let mut rng = GenRng::new(1, 0);
        for total in [20u32, 37, 100, 250, 251, 1000] {
            let spans = partition(&mut rng, total, (6, 10), (5, 9));
            assert!(!spans.is_empty());
            assert!(spans[0].0 >= 5, "outer wall at least the minimum");
            assert!(total as i32 - spans.last().unwrap().1 >= 5);
            for s in &spans {
                assert!((6..=10).contains(&(s.1 - s.0)), "{total}: {spans:?}");
            }
            for w in spans.windows(2) {
                assert!((5..=9).contains(&(w[1].0 - w[0].1)), "{total}: {spans:?}");
            }
        }
    }

    #[test]
    fn shipped_maze_has_many_loops() {
        let g = generate(&MazeParams::default()).unwrap();
        let s = map_stats(&g);
        let frac = s.free_cells * 100 / g.len();
        assert!((40..=60).contains(&frac), "free share {frac} %");
        // A perfect maze has no loops; the shipped one has dozens.
        assert!(s.loops >= 30, "{} loops", s.loops);
        let perfect =
            generate(&MazeParams { loop_percent: 0, room_count: 0, ..MazeParams::default() })
                .unwrap();
        assert_eq!(map_stats(&perfect).loops, 0);
    }

    #[test]
    fn bad_params_name_the_field() {
        let field_of = |p: MazeParams| match generate(&p) {
            Err(MapGenError::BadParam { field, .. }) => field,
            other => panic!("expected a bad parameter, got {:?}", other.map(|g| g.free_count())),
        };
        let narrow = MazeParams { corridor_width_min_m: 2, ..Default::default() };
        assert_eq!(field_of(narrow), "corridor_width_min_m");
        assert_eq!(field_of(MazeParams { width_m: 10, ..Default::default() }), "width_m");
        // Big enough for the grid, too small for one corridor between two walls.
        let cramped = MazeParams { height_m: 17, ..Default::default() };
        assert_eq!(field_of(cramped), "height_m");
        let inverted = MazeParams { wall_thickness_max_m: 3, ..Default::default() };
        assert_eq!(field_of(inverted), "wall_thickness_max_m");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(6))]
        #[test]
        fn any_seed_gives_a_valid_maze(seed in any::<u64>(), side in 16u32..120) {
            let p = MazeParams { seed, width_m: side + 24, height_m: 140 - side, ..MazeParams::default() };
            let s = map_stats(&generate(&p).unwrap());
            prop_assert!(s.closed_border && s.three_wide);
            prop_assert_eq!(s.free_components, 1);
        }
    }
}
