//! The drawing board the map generators share: a boolean canvas that starts as solid rock,
//! integer carving primitives (rectangles, discs swept along polylines), the clean-up pass
//! that turns a sketch into a valid map, and the structural checks the tests run on the result.
//!
//! It deliberately knows nothing about mazes, tunnels or streets; the generators decide what
//! to carve. Everything is integer arithmetic, so a sketch rasterises to the same cells on
//! every platform.
//!
//! **The clean-up guarantee.** [`Canvas::finish`] returns a grid whose free space is the union
//! of the free 3x3 blocks whose centres form **one** 4-connected set. A 3 m x 3 m square can
//! therefore slide (orthogonally, one cell at a time) from any position to any other and its
//! footprints cover every free cell: no passage is narrower than 3 cells, there are no
//! single-cell waists between two rooms, and the free cells form one component under
//! 8-connectivity without corner cutting.

use super::MapGenError;
use crate::grid::{Cell, Grid, GridGeometry, NEIGHBORS_4, NEIGHBORS_8, Truth, TruthGrid};
use crate::los::for_each_crossed;

/// A rectangle of cells, `x0..x1` by `y0..y1` (end exclusive), in canvas coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    pub fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Self {
        Self { x0, y0, x1, y1 }
    }
}

/// The cells of a round brush of a given diameter, as offsets from the brush's anchor cell.
///
/// An odd diameter `w` is centred on the anchor cell; an even one on the anchor's lower-right
/// corner, so that a sweep is `w` cells wide either way. In doubled coordinates (where cell
/// centres of an even brush sit on odd numbers) a cell belongs to the brush when its centre is
/// within `w` of the brush centre: `(2dx - e)² + (2dy - e)² ≤ w²`, with `e = 1` for even `w`.
#[derive(Clone, Debug)]
pub(crate) struct Brush {
    offsets: Vec<(i32, i32)>,
}

impl Brush {
    /// A round brush `diameter_cells` wide (at least 1).
    pub fn disc(diameter_cells: u32) -> Self {
        let w = i64::from(diameter_cells.max(1));
        let e = 1 - w % 2;
        let reach = (w / 2 + 1) as i32;
        let mut offsets = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let (ux, uy) = (2 * i64::from(dx) - e, 2 * i64::from(dy) - e);
                if ux * ux + uy * uy <= w * w {
                    offsets.push((dx, dy));
                }
            }
        }
        Self { offsets }
    }
}

/// A working raster, all rock at first. Cells outside it are ignored by every carve.
#[derive(Clone, Debug)]
pub(crate) struct Canvas {
    width: i32,
    height: i32,
    free: Vec<bool>,
}

impl Canvas {
    /// A `width` x `height` canvas of solid rock.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width: width as i32,
            height: height as i32,
            free: vec![false; width as usize * height as usize],
        }
    }

    #[inline]
    fn idx(&self, x: i32, y: i32) -> Option<usize> {
        (x >= 0 && y >= 0 && x < self.width && y < self.height)
            .then(|| y as usize * self.width as usize + x as usize)
    }

    /// Whether `c` is inside the canvas and free.
    #[cfg(test)]
    pub fn is_free(&self, c: Cell) -> bool {
        self.idx(c.x, c.y).is_some_and(|i| self.free[i])
    }

    /// Sets one cell (ignored outside the canvas).
    #[inline]
    pub fn set(&mut self, c: Cell, free: bool) {
        if let Some(i) = self.idx(c.x, c.y) {
            self.free[i] = free;
        }
    }

    /// Sets every cell of `r` that lies inside the canvas.
    pub fn fill_rect(&mut self, r: Rect, free: bool) {
        for y in r.y0.max(0)..r.y1.min(self.height) {
            for x in r.x0.max(0)..r.x1.min(self.width) {
                let i = y as usize * self.width as usize + x as usize;
                self.free[i] = free;
            }
        }
    }

    /// Frees the brush's cells around `c`.
    pub fn stamp(&mut self, c: Cell, brush: &Brush) {
        for &(dx, dy) in &brush.offsets {
            self.set(Cell::new(c.x + dx, c.y + dy), true);
        }
    }

    /// Sweeps `brush` along the straight segment `a`–`b`: it is stamped on every cell the
    /// centre-to-centre segment touches (the supercover walk of [`crate::los`]), ends included.
    pub fn carve_segment(&mut self, a: Cell, b: Cell, brush: &Brush) {
        self.stamp(a, brush);
        for_each_crossed(a, b, |c| {
            self.stamp(c, brush);
            true
        });
        self.stamp(b, brush);
    }

    /// Sweeps `brush` along a polyline.
    pub fn carve_polyline(&mut self, points: &[Cell], brush: &Brush) {
        if let [only] = points {
            self.stamp(*only, brush);
        }
        for pair in points.windows(2) {
            self.carve_segment(pair[0], pair[1], brush);
        }
    }

    /// Turns the sketch into a map with the guarantee in the module docs.
    ///
    /// In order: (1) an occupied border `border_cells` thick (at least 1); (2) rock islands —
    /// 8-connected occupied components that do not touch the border — smaller than
    /// `min_island_cells` become free (they are carving debris, not pillars); (3) the centres
    /// of fully free 3x3 blocks are found and only their largest 4-connected component is kept
    /// (ties: the component with the lowest cell index); (4) the free space becomes the union
    /// of those centres' 3x3 blocks, which removes slits under 3 cells, single-cell waists and
    /// every pocket not reachable from the main component.
    ///
    /// # Errors
    /// [`MapGenError::Empty`] when no free 3x3 block is left; [`MapGenError::Grid`] when the
    /// canvas size is not a valid grid.
    ///
    /// # Complexity
    /// `O(width · height)` time and memory.
    pub fn finish(
        mut self,
        border_cells: u32,
        min_island_cells: usize,
    ) -> Result<TruthGrid, MapGenError> {
        let (w, h) = (self.width, self.height);
        let t = border_cells.max(1) as i32;
        self.fill_rect(Rect::new(0, 0, w, t), false);
        self.fill_rect(Rect::new(0, h - t, w, h), false);
        self.fill_rect(Rect::new(0, 0, t, h), false);
        self.fill_rect(Rect::new(w - t, 0, w, h), false);

        if min_island_cells > 0 {
            let rock: Vec<bool> = self.free.iter().map(|&f| !f).collect();
            let (labels, sizes) = label_components(w, h, &rock, &NEIGHBORS_8);
            // The component holding cell 0 is the border ring (the border is solid rock).
            let border_label = labels[0];
            for (i, &l) in labels.iter().enumerate() {
                if l != NO_LABEL && l != border_label && sizes[l as usize] < min_island_cells {
                    self.free[i] = true;
                }
            }
        }

        let core = cores(w, h, &self.free);
        let (labels, sizes) = label_components(w, h, &core, &NEIGHBORS_4);
        // Largest component; `max_by` keeps the last maximum, so scan for the first one.
        let mut best: Option<(usize, usize)> = None;
        for (l, &s) in sizes.iter().enumerate() {
            if best.is_none_or(|(_, bs)| s > bs) {
                best = Some((l, s));
            }
        }
        let Some((keep, _)) = best else {
            return Err(MapGenError::Empty);
        };
        let mut free = vec![false; self.free.len()];
        for (i, &l) in labels.iter().enumerate() {
            if l as usize == keep && l != NO_LABEL {
                let (x, y) = ((i % w as usize) as i32, (i / w as usize) as i32);
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        free[((y + dy) * w + x + dx) as usize] = true;
                    }
                }
            }
        }
        let geom = GridGeometry::new(w as u32, h as u32, 1.0, [0.0, 0.0])?;
        let cells = free.into_iter().map(|f| if f { Truth::Free } else { Truth::Occupied });
        Ok(Grid::from_cells(geom, cells.collect())?)
    }
}

/// Label of a cell outside every component.
pub(crate) const NO_LABEL: u32 = u32::MAX;

/// Connected components of the `member` cells of a `w` x `h` raster under the given
/// neighbourhood. Returns each cell's component label ([`NO_LABEL`] for non-members) and each
/// component's size. Labels are numbered in order of each component's first cell (row-major),
/// so the result does not depend on anything but the raster.
///
/// # Complexity
/// `O(w · h)`, one explicit stack (no recursion).
pub(crate) fn label_components(
    w: i32,
    h: i32,
    member: &[bool],
    neighbours: &[(i32, i32)],
) -> (Vec<u32>, Vec<usize>) {
    let mut labels = vec![NO_LABEL; member.len()];
    let mut sizes = Vec::new();
    let mut stack = Vec::new();
    for start in 0..member.len() {
        if !member[start] || labels[start] != NO_LABEL {
            continue;
        }
        let label = sizes.len() as u32;
        let mut size = 0;
        labels[start] = label;
        stack.push(start);
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = ((i % w as usize) as i32, (i / w as usize) as i32);
            for &(dx, dy) in neighbours {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                let j = (ny * w + nx) as usize;
                if member[j] && labels[j] == NO_LABEL {
                    labels[j] = label;
                    stack.push(j);
                }
            }
        }
        sizes.push(size);
    }
    (labels, sizes)
}

/// Cells whose 3x3 block (the cell and its 8 neighbours) is entirely free and inside the
/// raster: the positions a 3 x 3 square can occupy.
pub(crate) fn cores(w: i32, h: i32, free: &[bool]) -> Vec<bool> {
    let mut core = vec![false; free.len()];
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            core[(y * w + x) as usize] =
                (-1..=1).all(|dy| (-1..=1).all(|dx| free[((y + dy) * w + x + dx) as usize]));
        }
    }
    core
}

/// The free cells of a grid as booleans, row-major.
#[cfg(test)]
pub(crate) fn free_mask(grid: &TruthGrid) -> Vec<bool> {
    grid.cells().iter().map(|&c| c == Truth::Free).collect()
}

/// Structural facts about a finished map, used by the tests.
#[cfg(test)]
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct MapStats {
    /// Number of free cells.
    pub free_cells: usize,
    /// Components of free cells under 8-connectivity without corner cutting, which is the
    /// same as 4-connectivity (a diagonal step needs both orthogonal neighbours free).
    pub free_components: usize,
    /// Independent loops of the free space: rock components that do not touch the border
    /// (each is an obstacle the free space goes round). With one free component this is the
    /// cycle rank of the free space.
    pub loops: usize,
    /// Whether the free space is covered by free 3x3 blocks whose centres are one
    /// 4-connected set (the guarantee of [`Canvas::finish`]).
    pub three_wide: bool,
    /// Whether every cell on the outer ring of the grid is occupied.
    pub closed_border: bool,
}

/// Computes [`MapStats`] from the grid alone (independently of how it was generated).
///
/// # Complexity
/// `O(width · height)`.
#[cfg(test)]
pub(crate) fn map_stats(grid: &TruthGrid) -> MapStats {
    let (w, h) = (grid.width() as i32, grid.height() as i32);
    let free = free_mask(grid);
    let free_cells = free.iter().filter(|&&f| f).count();
    let (_, free_sizes) = label_components(w, h, &free, &NEIGHBORS_4);
    let rock: Vec<bool> = free.iter().map(|&f| !f).collect();
    let (rock_labels, rock_sizes) = label_components(w, h, &rock, &NEIGHBORS_8);
    let closed_border = (0..w).all(|x| !free[x as usize] && !free[((h - 1) * w + x) as usize])
        && (0..h).all(|y| !free[(y * w) as usize] && !free[(y * w + w - 1) as usize]);
    // With a closed border all rock touching the edge is one component (the border ring).
    let loops = if closed_border { rock_sizes.len() - 1 } else { rock_sizes.len() };
    debug_assert!(!closed_border || rock_labels[0] == 0);

    let core = cores(w, h, &free);
    let (_, core_sizes) = label_components(w, h, &core, &NEIGHBORS_4);
    let mut covered = vec![false; free.len()];
    for (i, _) in core.iter().enumerate().filter(|(_, c)| **c) {
        let (x, y) = ((i % w as usize) as i32, (i / w as usize) as i32);
        for &(dx, dy) in NEIGHBORS_8.iter().chain(&[(0, 0)]) {
            covered[((y + dy) * w + x + dx) as usize] = true;
        }
    }
    let three_wide = core_sizes.len() == 1 && covered == free;
    MapStats { free_cells, free_components: free_sizes.len(), loops, three_wide, closed_border }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn canvas(rows: &[&str]) -> Canvas {
        let mut c = Canvas::new(rows[0].len() as u32, rows.len() as u32);
        for (y, row) in rows.iter().enumerate() {
            for (x, b) in row.bytes().enumerate() {
                c.set(Cell::new(x as i32, y as i32), b == b'.');
            }
        }
        c
    }

    fn ascii(grid: &TruthGrid) -> Vec<String> {
        grid.cells()
            .chunks(grid.width() as usize)
            .map(|r| r.iter().map(|&c| if c == Truth::Free { '.' } else { '#' }).collect())
            .collect()
    }

    #[test]
    fn brush_widths() {
        for w in 1..=9u32 {
            let b = Brush::disc(w);
            let xs: Vec<i32> = b.offsets.iter().filter(|o| o.1 == 0).map(|o| o.0).collect();
            let span = xs.iter().max().unwrap() - xs.iter().min().unwrap() + 1;
            assert_eq!(span, w as i32, "diameter {w}");
            let ys: Vec<i32> = b.offsets.iter().filter(|o| o.0 == 0).map(|o| o.1).collect();
            assert_eq!(ys.iter().max().unwrap() - ys.iter().min().unwrap() + 1, w as i32);
        }
    }

    #[test]
    fn finish_drops_slits_waists_and_pockets() {
        // A 3-wide room on the left; a hall only 2 rows high running east from it into a
        // 1-row spur that reaches the edge; a pocket 2 cells wide below.
        let c = canvas(&[
            "##############",
            "#...##########",
            "#.........####",
            "#.........####",
            "#...#####.....",
            "####..########",
            "####...#######",
            "#####..#######",
            "##############",
        ]);
        let g = c.finish(1, 0).unwrap();
        assert_eq!(
            ascii(&g),
            [
                "##############",
                "#...##########",
                "#...##########",
                "#...##########",
                "#...##########",
                "##############",
                "##############",
                "##############",
                "##############",
            ]
        );
        let s = map_stats(&g);
        assert_eq!((s.free_cells, s.free_components, s.loops), (12, 1, 0));
        assert!(s.three_wide && s.closed_border);
    }

    #[test]
    fn small_islands_are_debris_large_ones_pillars() {
        let rows = [
            "###########",
            "#.........#",
            "#.........#",
            "#.........#",
            "#...#...###",
            "#.......###",
            "#.........#",
            "#.........#",
            "###########",
        ];
        // The one-cell island at (4, 4) goes at threshold 2, stays at threshold 1.
        let g = canvas(&rows).finish(1, 2).unwrap();
        assert!(g.is_free(Cell::new(4, 4)));
        assert_eq!(map_stats(&g).loops, 0);
        let g = canvas(&rows).finish(1, 1).unwrap();
        assert!(!g.is_free(Cell::new(4, 4)));
        let s = map_stats(&g);
        assert_eq!(s.loops, 1);
        assert!(s.three_wide);
    }

    #[test]
    fn stats_see_waists_and_open_borders() {
        let g = crate::formats::movingai::parse(
            "type octile\nheight 7\nwidth 7\nmap\n@@@@@@@\n@...@@@\n@...@@@\n@.....@\n@@@...@\n@@@...@\n@@@@@@@\n",
        )
        .unwrap();
        let s = map_stats(&g);
        assert_eq!((s.free_components, s.loops), (1, 0));
        assert!(!s.three_wide, "two 3x3 rooms sharing one cell are not 3 wide");
        let g =
            crate::formats::movingai::parse("type octile\nheight 3\nwidth 3\nmap\n...\n...\n...\n")
                .unwrap();
        assert!(!map_stats(&g).closed_border);
    }

    #[test]
    fn nothing_left_is_an_error() {
        assert_eq!(canvas(&["#####", "#..##", "#####"]).finish(1, 0), Err(MapGenError::Empty));
    }
}
