//! Planning graphs over passable space: `G_move` (which lattice vertices a robot can drive
//! between in a straight line) and `G_comm` (which vertex pairs can communicate), sharing one
//! vertex set.
//!
//! Vertices sit on a square lattice of `spacing_cells`: one per `spacing × spacing` block,
//! at the block's centre cell when that is passable, otherwise at the block's passable cell
//! nearest the centre (ties: lowest index), and none when the block has no passable cell.
//! `G_move` joins vertices of neighbouring blocks (8-neighbourhood) whose straight segment is
//! collision free under [`crate::los`], weighted by Euclidean length in **cells**. `G_comm`
//! joins vertex pairs that satisfy a [`CommModel`]; it is built from each vertex's *visible
//! set* (one shadowcast per vertex, [`crate::visibility`]) for line-of-sight models and from
//! the blocks within range otherwise, never by testing all `O(V²)` pairs.
//!
//! What "passable" and "blocked" mean is the caller's: the true map for analysis, the belief
//! (unknown counts as blocked) for a robot planning a meeting it can rely on.

use crate::comm::CommModel;
use crate::grid::{Cell, GridGeometry};
use crate::los::los;
use crate::visibility::{FovScratch, for_each_visible};
use petgraph::graph::{NodeIndex, UnGraph};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

const NO_VERTEX: u32 = u32::MAX;

/// The lattice vertex set and `G_move`.
#[derive(Debug, Clone)]
pub struct PlanningGraph {
    geom: GridGeometry,
    spacing: u32,
    blocks_w: u32,
    blocks_h: u32,
    /// Vertex id per lattice block, or `NO_VERTEX`.
    block_vertex: Vec<u32>,
    /// `G_move`: node weight = the vertex's cell, edge weight = length in cells.
    g_move: UnGraph<Cell, f64>,
}

/// Reusable buffers for graph queries on one grid.
#[derive(Debug, Clone, Default)]
pub struct GraphScratch {
    pub(crate) fov: FovScratch,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

impl PlanningGraph {
    /// Builds the vertex set and `G_move` over cells where `passable` holds.
    ///
    /// # Complexity
    /// `O(map + V · spacing)`: one pass over the cells of each block to snap its vertex, then
    /// at most four straight-line checks of length `O(spacing)` per vertex.
    pub fn build(
        geom: &GridGeometry,
        passable: impl Fn(usize) -> bool,
        spacing_cells: u32,
    ) -> Self {
        let s = spacing_cells.max(1);
        let blocks_w = geom.width().div_ceil(s);
        let blocks_h = geom.height().div_ceil(s);
        let mut block_vertex = vec![NO_VERTEX; (blocks_w * blocks_h) as usize];
        let mut g_move = UnGraph::<Cell, f64>::default();
        for by in 0..blocks_h {
            for bx in 0..blocks_w {
                let x0 = (bx * s) as i32;
                let y0 = (by * s) as i32;
                let x1 = (((bx + 1) * s).min(geom.width())) as i32;
                let y1 = (((by + 1) * s).min(geom.height())) as i32;
                let centre = Cell::new((x0 + x1 - 1) / 2, (y0 + y1 - 1) / 2);
                let mut best: Option<(i64, usize)> = None;
                if passable(geom.idx(centre)) {
                    best = Some((0, geom.idx(centre)));
                } else {
                    for y in y0..y1 {
                        for x in x0..x1 {
                            let c = Cell::new(x, y);
                            let i = geom.idx(c);
                            if passable(i) {
                                let key = (c.dist2_cells(centre), i);
                                if best.is_none_or(|b| key < b) {
                                    best = Some(key);
                                }
                            }
                        }
                    }
                }
                if let Some((_, i)) = best {
                    let v = g_move.add_node(geom.cell(i));
                    block_vertex[(by * blocks_w + bx) as usize] = v.index() as u32;
                }
            }
        }
        let blocked = |c: Cell| geom.try_idx(c).is_none_or(|i| !passable(i));
        for by in 0..blocks_h as i32 {
            for bx in 0..blocks_w as i32 {
                let u = block_vertex[(by as u32 * blocks_w + bx as u32) as usize];
                if u == NO_VERTEX {
                    continue;
                }
                // Half of the 8-neighbourhood, so each pair is considered once.
                for (dx, dy) in [(1, 0), (-1, 1), (0, 1), (1, 1)] {
                    let (nx, ny) = (bx + dx, by + dy);
                    if nx < 0 || ny < 0 || nx >= blocks_w as i32 || ny >= blocks_h as i32 {
                        continue;
                    }
                    let v = block_vertex[(ny as u32 * blocks_w + nx as u32) as usize];
                    if v == NO_VERTEX {
                        continue;
                    }
                    let (cu, cv) =
                        (g_move[NodeIndex::new(u as usize)], g_move[NodeIndex::new(v as usize)]);
                    if los(cu, cv, blocked) {
                        g_move.add_edge(
                            NodeIndex::new(u as usize),
                            NodeIndex::new(v as usize),
                            cu.dist_cells(cv),
                        );
                    }
                }
            }
        }
        Self { geom: *geom, spacing: s, blocks_w, blocks_h, block_vertex, g_move }
    }

    /// `G_move`.
    pub fn g_move(&self) -> &UnGraph<Cell, f64> {
        &self.g_move
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.g_move.node_count()
    }

    /// The cell of vertex `v`.
    #[inline]
    pub fn cell(&self, v: u32) -> Cell {
        self.g_move[NodeIndex::new(v as usize)]
    }

    /// Lattice spacing in cells.
    pub fn spacing_cells(&self) -> u32 {
        self.spacing
    }

    /// The grid geometry the graph was built on.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geom
    }

    /// The vertex standing exactly on `cell`, if any.
    #[inline]
    pub fn vertex_at(&self, cell: Cell) -> Option<u32> {
        if !self.geom.contains(cell) {
            return None;
        }
        let b = (cell.y as u32 / self.spacing) * self.blocks_w + cell.x as u32 / self.spacing;
        let v = self.block_vertex[b as usize];
        (v != NO_VERTEX && self.cell(v) == cell).then_some(v)
    }

    /// The vertex nearest to a point given in cell coordinates (Euclidean; ties: lowest id),
    /// or `None` for an empty graph.
    ///
    /// # Complexity
    /// `O(r²)` blocks for the ring radius `r` at which the first vertex is found.
    pub fn nearest_vertex(&self, p: [f64; 2]) -> Option<u32> {
        self.nearest_vertex_where(p, |_| true)
    }

    /// The nearest vertex to `p` among those `accept` admits (Euclidean; ties: lowest id).
    ///
    /// # Complexity
    /// As [`Self::nearest_vertex`], over the rings it has to search.
    pub fn nearest_vertex_where(&self, p: [f64; 2], accept: impl Fn(u32) -> bool) -> Option<u32> {
        if self.vertex_count() == 0 {
            return None;
        }
        let s = f64::from(self.spacing);
        let bx = ((p[0] / s).floor() as i64).clamp(0, i64::from(self.blocks_w) - 1);
        let by = ((p[1] / s).floor() as i64).clamp(0, i64::from(self.blocks_h) - 1);
        let mut best: Option<(f64, u32)> = None;
        let max_r = i64::from(self.blocks_w.max(self.blocks_h));
        for r in 0..=max_r {
            // Any vertex in ring r is at least (r − 1) · spacing away.
            if let Some((d2, _)) = best {
                let lb = ((r - 1).max(0) as f64) * s;
                if lb * lb > d2 {
                    break;
                }
            }
            for y in by - r..=by + r {
                for x in bx - r..=bx + r {
                    if (y - by).abs() != r && (x - bx).abs() != r {
                        continue;
                    }
                    if x < 0
                        || y < 0
                        || x >= i64::from(self.blocks_w)
                        || y >= i64::from(self.blocks_h)
                    {
                        continue;
                    }
                    let v = self.block_vertex[(y as u32 * self.blocks_w + x as u32) as usize];
                    if v == NO_VERTEX || !accept(v) {
                        continue;
                    }
                    let c = self.cell(v);
                    let d2 = (f64::from(c.x) - p[0]).powi(2) + (f64::from(c.y) - p[1]).powi(2);
                    if best.is_none_or(|(bd, bv)| d2.total_cmp(&bd).then(v.cmp(&bv)).is_lt()) {
                        best = Some((d2, v));
                    }
                }
            }
        }
        best.map(|(_, v)| v)
    }

    /// Connected-component label of every vertex of `G_move` (labels are the lowest vertex id
    /// of each component).
    ///
    /// # Complexity
    /// `O(V + E)`.
    pub fn component_labels(&self) -> Vec<u32> {
        let n = self.vertex_count();
        let mut label = vec![u32::MAX; n];
        let mut stack = Vec::new();
        for s in 0..n {
            if label[s] != u32::MAX {
                continue;
            }
            label[s] = s as u32;
            stack.push(s);
            while let Some(u) = stack.pop() {
                for v in self.g_move.neighbors(NodeIndex::new(u)) {
                    if label[v.index()] == u32::MAX {
                        label[v.index()] = s as u32;
                        stack.push(v.index());
                    }
                }
            }
        }
        label
    }

    /// Shortest `G_move` distances (cells) from `source` to every vertex, written to `dist`
    /// (`f64::INFINITY` where unreachable).
    ///
    /// # Complexity
    /// `O((V + E) log V)`.
    pub fn move_distances(&self, source: u32, dist: &mut Vec<f64>, scratch: &mut GraphScratch) {
        dist.clear();
        dist.resize(self.vertex_count(), f64::INFINITY);
        let heap = &mut scratch.heap;
        heap.clear();
        dist[source as usize] = 0.0;
        heap.push(Reverse((0f64.to_bits(), source)));
        while let Some(Reverse((key, u))) = heap.pop() {
            let du = f64::from_bits(key);
            if du > dist[u as usize] {
                continue;
            }
            for e in self.g_move.edges(NodeIndex::new(u as usize)) {
                use petgraph::visit::EdgeRef;
                let v = if e.source().index() == u as usize { e.target() } else { e.source() };
                let nd = du + *e.weight();
                if nd < dist[v.index()] {
                    dist[v.index()] = nd;
                    heap.push(Reverse((nd.to_bits(), v.index() as u32)));
                }
            }
        }
    }

    /// The `G_comm` neighbours of vertex `v` under `model`, ascending, written to `out`.
    /// `blocked` says which cells stop sight and radio (and should answer `true` outside the
    /// map).
    ///
    /// # Complexity
    /// Line of sight: one shadowcast, `O(visible cells)`. Other models: `O(vertices within
    /// range · range)`.
    pub fn comm_neighbors(
        &self,
        v: u32,
        model: &CommModel,
        blocked: &impl Fn(Cell) -> bool,
        scratch: &mut GraphScratch,
        out: &mut Vec<u32>,
    ) {
        out.clear();
        let res = self.geom.resolution_m();
        let origin = self.cell(v);
        let range_cells = model.max_range_m() / res;
        if model.is_line_of_sight() {
            for_each_visible(origin, range_cells, &self.geom, blocked, &mut scratch.fov, |c| {
                if let Some(u) = self.vertex_at(c)
                    && u != v
                {
                    out.push(u);
                }
            });
        } else {
            let s = f64::from(self.spacing);
            let rb = (range_cells / s).ceil() as i64 + 1;
            let (bx, by) = (
                i64::from(origin.x as u32 / self.spacing),
                i64::from(origin.y as u32 / self.spacing),
            );
            for y in (by - rb).max(0)..=(by + rb).min(i64::from(self.blocks_h) - 1) {
                for x in (bx - rb).max(0)..=(bx + rb).min(i64::from(self.blocks_w) - 1) {
                    let u = self.block_vertex[(y as u32 * self.blocks_w + x as u32) as usize];
                    if u != NO_VERTEX
                        && u != v
                        && model.in_comms(origin, self.cell(u), res, blocked)
                    {
                        out.push(u);
                    }
                }
            }
        }
        out.sort_unstable();
    }

    /// The whole `G_comm` as an edge list `(u, v)` with `u < v`, ascending.
    ///
    /// # Complexity
    /// `V` calls of [`Self::comm_neighbors`].
    pub fn comm_edges(
        &self,
        model: &CommModel,
        blocked: &impl Fn(Cell) -> bool,
    ) -> Vec<(u32, u32)> {
        let mut scratch = GraphScratch::default();
        let mut nb = Vec::new();
        let mut edges = Vec::new();
        for v in 0..self.vertex_count() as u32 {
            self.comm_neighbors(v, model, blocked, &mut scratch, &mut nb);
            edges.extend(nb.iter().filter(|&&u| u > v).map(|&u| (v, u)));
        }
        edges
    }

    /// `G_comm` as a petgraph graph on the same vertex ids as `G_move`.
    pub fn comm_graph(
        &self,
        model: &CommModel,
        blocked: &impl Fn(Cell) -> bool,
    ) -> UnGraph<Cell, ()> {
        let mut g = self.g_move.filter_map(|_, &c| Some(c), |_, _| None::<()>);
        for (u, v) in self.comm_edges(model, blocked) {
            g.add_edge(NodeIndex::new(u as usize), NodeIndex::new(v as usize), ());
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(w: u32, h: u32) -> (GridGeometry, Vec<bool>) {
        (GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap(), vec![true; (w * h) as usize])
    }

    #[test]
    fn lattice_on_open_ground() {
        let (geom, free) = open(20, 10);
        let g = PlanningGraph::build(&geom, |i| free[i], 5);
        assert_eq!(g.vertex_count(), 8);
        assert_eq!(g.cell(0), Cell::new(2, 2));
        // 4 x 2 blocks: 3·2 horizontal + 4 vertical + 2·3 diagonal edges.
        assert_eq!(g.g_move().edge_count(), 16);
        assert_eq!(g.vertex_at(Cell::new(7, 2)), Some(1));
        assert_eq!(g.vertex_at(Cell::new(7, 3)), None);
        assert_eq!(g.nearest_vertex([8.0, 3.0]), Some(1));
        // Without vertex 1, (12, 2) and (7, 7) are equally near: the lower id wins.
        assert_eq!(g.nearest_vertex_where([8.0, 3.0], |v| v != 1), Some(2));
        assert!(g.component_labels().iter().all(|&l| l == 0));
        let mut d = Vec::new();
        g.move_distances(0, &mut d, &mut GraphScratch::default());
        assert_eq!(d[3], 15.0);
        assert!((d[7] - (10.0 + 50f64.sqrt())).abs() < 1e-9);
    }

    #[test]
    fn walls_cut_move_and_comm_edges() {
        // A wall at x = 7 splits the map except for a gap in row 0.
        let (geom, mut free) = open(15, 5);
        for y in 1..5 {
            free[geom.idx(Cell::new(7, y))] = false;
        }
        let g = PlanningGraph::build(&geom, |i| free[i], 5);
        let blocked = |c: Cell| geom.try_idx(c).is_none_or(|i| !free[i]);
        // Middle block's centre (7, 2) is a wall: snapped to the nearest free cell.
        assert_eq!(g.cell(1), Cell::new(6, 2));
        let los = CommModel::LineOfSight { range_m: 100.0 };
        let disk = CommModel::Disk { range_m: 100.0 };
        let e_los = g.comm_edges(&los, &blocked);
        let e_disk = g.comm_edges(&disk, &blocked);
        assert_eq!(e_disk, vec![(0, 1), (0, 2), (1, 2)]);
        assert!(!e_los.contains(&(0, 2)), "the wall hides vertex 2 from vertex 0");
        assert!(e_los.contains(&(0, 1)));
    }

    #[test]
    fn comm_edges_equal_pairwise_check() {
        // The visible-set construction agrees with testing every pair directly.
        let (geom, mut free) = open(40, 30);
        let mut s = 12345u64;
        for f in free.iter_mut() {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            *f = s % 100 >= 25;
        }
        let g = PlanningGraph::build(&geom, |i| free[i], 3);
        let blocked = |c: Cell| geom.try_idx(c).is_none_or(|i| !free[i]);
        let model = CommModel::LineOfSight { range_m: 12.0 };
        let got = g.comm_edges(&model, &blocked);
        let mut want = Vec::new();
        for u in 0..g.vertex_count() as u32 {
            for v in u + 1..g.vertex_count() as u32 {
                if model.in_comms(g.cell(u), g.cell(v), 1.0, blocked) {
                    want.push((u, v));
                }
            }
        }
        assert_eq!(got, want);
        assert!(!got.is_empty());
    }
}
