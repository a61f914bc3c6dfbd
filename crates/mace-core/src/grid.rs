//! Occupancy grids: the ground truth (free / occupied) and a robot's belief (unknown / free /
//! occupied), their geometry (resolution, origin) and world ↔ cell conversion.
//!
//! Storage is one byte per cell, row-major, with row 0 the **top** row as in map files and
//! images. The world frame is the usual robotics one: `x` east, `y` north, metres, with
//! `origin_m` the world position of the lower-left corner of the grid (the ROS map_server
//! convention). This module does no I/O; parsers live in [`crate::formats`].

use serde::{Deserialize, Serialize};

/// Integer cell coordinates: `x` is the column (0 = west), `y` the row (0 = top).
///
/// Coordinates are signed so that neighbour arithmetic near the border needs no special
/// cases; cells outside the grid are simply not [`GridGeometry::contains`]ed.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
)]
pub struct Cell {
    /// Column, 0 = west edge.
    pub x: i32,
    /// Row, 0 = top (north) edge.
    pub y: i32,
}

impl Cell {
    /// A cell from its column and row.
    #[inline]
    pub const fn new(x: i32, y: i32) -> Self {
        Self { x, y }
    }

    /// Euclidean distance between cell centres, in cells.
    #[inline]
    pub fn dist_cells(self, other: Cell) -> f64 {
        (self.dist2_cells(other) as f64).sqrt()
    }

    /// Squared Euclidean distance between cell centres, in cells² (exact).
    #[inline]
    pub fn dist2_cells(self, other: Cell) -> i64 {
        let dx = i64::from(self.x - other.x);
        let dy = i64::from(self.y - other.y);
        dx * dx + dy * dy
    }

    /// Octile distance (8-connected moves, diagonal √2), in cells: a lower bound on any
    /// grid path length and the A* heuristic.
    #[inline]
    pub fn octile_cells(self, other: Cell) -> f64 {
        let dx = (self.x - other.x).unsigned_abs() as f64;
        let dy = (self.y - other.y).unsigned_abs() as f64;
        let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
        hi - lo + lo * std::f64::consts::SQRT_2
    }
}

/// Size, resolution and placement of a grid. Validated at construction, so every method
/// is infallible.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridGeometry {
    width: u32,
    height: u32,
    resolution_m: f64,
    origin_m: [f64; 2],
}

/// Why a grid could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// Width or height is zero, or the cell count does not fit in a `u32` index.
    #[error("grid size {width} x {height} is empty or too large (at most 2^32 - 1 cells)")]
    BadSize {
        /// Requested width in cells.
        width: u32,
        /// Requested height in cells.
        height: u32,
    },
    /// Resolution is not a positive finite number.
    #[error("resolution {0} m/cell must be positive and finite")]
    BadResolution(f64),
    /// Origin is not finite.
    #[error("origin [{0}, {1}] must be finite")]
    BadOrigin(f64, f64),
    /// The cell buffer does not have `width * height` entries.
    #[error("{got} cells given for a {width} x {height} grid")]
    CellCount {
        /// Width in cells.
        width: u32,
        /// Height in cells.
        height: u32,
        /// Number of cells supplied.
        got: usize,
    },
}

impl GridGeometry {
    /// Geometry of a `width` x `height` grid of `resolution_m` metres per cell whose
    /// lower-left corner sits at `origin_m` in the world frame.
    pub fn new(
        width: u32,
        height: u32,
        resolution_m: f64,
        origin_m: [f64; 2],
    ) -> Result<Self, GridError> {
        let cells = u64::from(width) * u64::from(height);
        if width == 0 || height == 0 || cells >= u64::from(u32::MAX) || width > i32::MAX as u32 {
            return Err(GridError::BadSize { width, height });
        }
        if !(resolution_m.is_finite() && resolution_m > 0.0) {
            return Err(GridError::BadResolution(resolution_m));
        }
        if !(origin_m[0].is_finite() && origin_m[1].is_finite()) {
            return Err(GridError::BadOrigin(origin_m[0], origin_m[1]));
        }
        Ok(Self { width, height, resolution_m, origin_m })
    }

    /// Width in cells.
    #[inline]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in cells.
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of cells.
    #[inline]
    pub fn len(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Always false: a grid has at least one cell.
    #[inline]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Metres per cell.
    #[inline]
    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// World position of the grid's lower-left corner, metres.
    #[inline]
    pub fn origin_m(&self) -> [f64; 2] {
        self.origin_m
    }

    /// Width and height in metres.
    pub fn extent_m(&self) -> [f64; 2] {
        [f64::from(self.width) * self.resolution_m, f64::from(self.height) * self.resolution_m]
    }

    /// Whether `cell` lies inside the grid.
    #[inline]
    pub fn contains(&self, cell: Cell) -> bool {
        cell.x >= 0 && cell.y >= 0 && (cell.x as u32) < self.width && (cell.y as u32) < self.height
    }

    /// Flat index of a cell known to be inside the grid.
    #[inline]
    pub fn idx(&self, cell: Cell) -> usize {
        debug_assert!(self.contains(cell), "{cell:?} outside {}x{}", self.width, self.height);
        cell.y as usize * self.width as usize + cell.x as usize
    }

    /// Flat index of `cell`, or `None` outside the grid.
    #[inline]
    pub fn try_idx(&self, cell: Cell) -> Option<usize> {
        self.contains(cell).then(|| self.idx(cell))
    }

    /// Cell of a flat index.
    #[inline]
    pub fn cell(&self, idx: usize) -> Cell {
        let w = self.width as usize;
        Cell::new((idx % w) as i32, (idx / w) as i32)
    }

    /// World position (metres) of a cell's centre.
    pub fn cell_center_m(&self, cell: Cell) -> [f64; 2] {
        let r = self.resolution_m;
        [
            self.origin_m[0] + (f64::from(cell.x) + 0.5) * r,
            self.origin_m[1] + (f64::from(self.height as i32 - 1 - cell.y) + 0.5) * r,
        ]
    }

    /// The cell containing a world position, or `None` outside the grid.
    pub fn world_to_cell(&self, p_m: [f64; 2]) -> Option<Cell> {
        let fx = ((p_m[0] - self.origin_m[0]) / self.resolution_m).floor();
        let fy_up = ((p_m[1] - self.origin_m[1]) / self.resolution_m).floor();
        if !(fx.is_finite() && fy_up.is_finite()) {
            return None;
        }
        if fx < 0.0 || fy_up < 0.0 || fx >= f64::from(self.width) || fy_up >= f64::from(self.height)
        {
            return None;
        }
        Some(Cell::new(fx as i32, self.height as i32 - 1 - fy_up as i32))
    }

    /// Converts a length in metres to cells.
    #[inline]
    pub fn m_to_cells(&self, len_m: f64) -> f64 {
        len_m / self.resolution_m
    }
}

/// Ground-truth state of a cell.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum Truth {
    /// Traversable and transparent.
    #[default]
    Free = 0,
    /// A wall: blocks movement, sight and (for line-of-sight models) radio.
    Occupied = 1,
}

/// A robot's belief about a cell.
///
/// The discriminants are ordered by fusion priority (occupied > free > unknown), so fusing
/// two beliefs is `max` ([`Belief::fuse`]).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
)]
#[repr(u8)]
pub enum Belief {
    /// Never observed.
    #[default]
    Unknown = 0,
    /// Observed free.
    Free = 1,
    /// Observed occupied.
    Occupied = 2,
}

impl Belief {
    /// The fusion rule: occupied beats free beats unknown.
    #[inline]
    pub fn fuse(self, other: Belief) -> Belief {
        self.max(other)
    }

    /// Whether the cell has been observed.
    #[inline]
    pub fn is_known(self) -> bool {
        self != Belief::Unknown
    }
}

impl From<Truth> for Belief {
    fn from(t: Truth) -> Self {
        match t {
            Truth::Free => Belief::Free,
            Truth::Occupied => Belief::Occupied,
        }
    }
}

/// A dense grid of `T`, row-major, row 0 on top.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<T> {
    geom: GridGeometry,
    cells: Vec<T>,
}

/// The world as it is.
pub type TruthGrid = Grid<Truth>;
/// What one robot knows of the world.
pub type BeliefGrid = Grid<Belief>;

impl<T: Copy> Grid<T> {
    /// A grid with every cell set to `fill`.
    pub fn filled(geom: GridGeometry, fill: T) -> Self {
        Self { geom, cells: vec![fill; geom.len()] }
    }

    /// A grid from row-major cells (row 0 on top).
    pub fn from_cells(geom: GridGeometry, cells: Vec<T>) -> Result<Self, GridError> {
        if cells.len() != geom.len() {
            return Err(GridError::CellCount {
                width: geom.width,
                height: geom.height,
                got: cells.len(),
            });
        }
        Ok(Self { geom, cells })
    }

    /// The grid's geometry.
    #[inline]
    pub fn geometry(&self) -> &GridGeometry {
        &self.geom
    }

    /// Width in cells.
    #[inline]
    pub fn width(&self) -> u32 {
        self.geom.width
    }

    /// Height in cells.
    #[inline]
    pub fn height(&self) -> u32 {
        self.geom.height
    }

    /// Number of cells.
    #[inline]
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Always false: a grid has at least one cell.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Value at a flat index.
    #[inline]
    pub fn at(&self, idx: usize) -> T {
        self.cells[idx]
    }

    /// Value at a cell, or `None` outside the grid.
    #[inline]
    pub fn get(&self, cell: Cell) -> Option<T> {
        self.geom.try_idx(cell).map(|i| self.cells[i])
    }

    /// Sets the value at a flat index.
    #[inline]
    pub fn set(&mut self, idx: usize, value: T) {
        self.cells[idx] = value;
    }

    /// All cells, row-major.
    #[inline]
    pub fn cells(&self) -> &[T] {
        &self.cells
    }

    /// All cells, row-major, mutable.
    #[inline]
    pub fn cells_mut(&mut self) -> &mut [T] {
        &mut self.cells
    }

    /// The same grid with each cell mapped through `f`.
    pub fn map<U: Copy>(&self, f: impl Fn(T) -> U) -> Grid<U> {
        Grid { geom: self.geom, cells: self.cells.iter().map(|&c| f(c)).collect() }
    }
}

impl TruthGrid {
    /// Whether `cell` is inside the grid and free. Cells outside the grid are occupied.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        self.get(cell) == Some(Truth::Free)
    }

    /// Whether `cell` blocks sight: occupied or outside the grid.
    #[inline]
    pub fn is_blocked(&self, cell: Cell) -> bool {
        self.get(cell) != Some(Truth::Free)
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c == Truth::Free).count()
    }

    /// The free areas by the movement rule (8-connected, no corner cutting): a label per
    /// cell (`u32::MAX` for occupied cells), numbered in row-major order of each area's
    /// first cell, and the number of areas ([`free_component_labels`]).
    ///
    /// # Complexity
    /// `O(cells)`.
    pub fn free_components(&self) -> (Vec<u32>, usize) {
        let free: Vec<bool> = self.cells.iter().map(|&c| c == Truth::Free).collect();
        free_component_labels(&self.geom, &free)
    }
}

impl BeliefGrid {
    /// An all-unknown belief over `geom`.
    pub fn unknown(geom: GridGeometry) -> Self {
        Self::filled(geom, Belief::Unknown)
    }

    /// Whether `cell` is inside the grid and believed free.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        self.get(cell) == Some(Belief::Free)
    }
}

/// The eight neighbour offsets, orthogonal ones first (E, S, W, N, then diagonals).
pub const NEIGHBORS_8: [(i32, i32); 8] =
    [(1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1)];

/// The four orthogonal neighbour offsets.
pub const NEIGHBORS_4: [(i32, i32); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// The free areas of a map given as one `free` flag per cell, by the movement rule
/// (8-connected, no corner cutting): a label per cell (`u32::MAX` for blocked cells), numbered
/// in row-major order of each area's first cell, and the number of areas. A plain flood fill,
/// independent of the planning-graph code, so the graph tests can check `G_move` against it.
///
/// # Complexity
/// `O(cells)`.
pub fn free_component_labels(geom: &GridGeometry, free: &[bool]) -> (Vec<u32>, usize) {
    let (w, h) = (geom.width() as i64, geom.height() as i64);
    let at = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && free[(y * w + x) as usize];
    let mut label = vec![u32::MAX; free.len()];
    let mut stack = Vec::new();
    let mut count = 0u32;
    for start in 0..free.len() {
        if !free[start] || label[start] != u32::MAX {
            continue;
        }
        label[start] = count;
        stack.push(start);
        while let Some(u) = stack.pop() {
            let (x, y) = ((u as i64) % w, (u as i64) / w);
            for (dx, dy) in NEIGHBORS_8 {
                let (nx, ny) = (x + i64::from(dx), y + i64::from(dy));
                let ok = at(nx, ny) && (dx == 0 || dy == 0 || (at(nx, y) && at(x, ny)));
                let v = (ny * w + nx) as usize;
                if ok && label[v] == u32::MAX {
                    label[v] = count;
                    stack.push(v);
                }
            }
        }
        count += 1;
    }
    (label, count as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom() -> GridGeometry {
        GridGeometry::new(4, 3, 0.5, [10.0, -2.0]).unwrap()
    }

    #[test]
    fn index_round_trip() {
        let g = geom();
        for idx in 0..g.len() {
            assert_eq!(g.idx(g.cell(idx)), idx);
        }
        assert_eq!(g.try_idx(Cell::new(4, 0)), None);
        assert_eq!(g.try_idx(Cell::new(-1, 0)), None);
    }

    #[test]
    fn world_round_trip_uses_lower_left_origin() {
        let g = geom();
        // Row 2 is the bottom row, so its centre is half a cell above the origin.
        assert_eq!(g.cell_center_m(Cell::new(0, 2)), [10.25, -1.75]);
        assert_eq!(g.cell_center_m(Cell::new(3, 0)), [11.75, -0.75]);
        for idx in 0..g.len() {
            let c = g.cell(idx);
            assert_eq!(g.world_to_cell(g.cell_center_m(c)), Some(c));
        }
        assert_eq!(g.world_to_cell([9.99, -1.0]), None);
        assert_eq!(g.world_to_cell([10.0, -0.5]), None, "top edge is exclusive");
    }

    #[test]
    fn bad_geometry_is_rejected() {
        assert!(GridGeometry::new(0, 3, 1.0, [0.0, 0.0]).is_err());
        assert!(GridGeometry::new(3, 3, 0.0, [0.0, 0.0]).is_err());
        assert!(GridGeometry::new(3, 3, f64::NAN, [0.0, 0.0]).is_err());
        assert!(GridGeometry::new(3, 3, 1.0, [f64::INFINITY, 0.0]).is_err());
        assert!(Grid::from_cells(geom(), vec![Truth::Free; 3]).is_err());
    }

    #[test]
    fn fusion_priority() {
        use Belief::*;
        assert_eq!(Unknown.fuse(Free), Free);
        assert_eq!(Free.fuse(Occupied), Occupied);
        assert_eq!(Occupied.fuse(Unknown), Occupied);
    }

    #[test]
    fn octile_distance() {
        let a = Cell::new(0, 0);
        assert!((a.octile_cells(Cell::new(3, 1)) - (2.0 + 2f64.sqrt())).abs() < 1e-12);
        assert_eq!(a.dist2_cells(Cell::new(3, 4)), 25);
    }
}
