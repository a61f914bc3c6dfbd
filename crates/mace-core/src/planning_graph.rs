//! Planning graphs over passable space: `G_move` (which vertices a robot can drive between,
//! and how far) and `G_comm` (which vertex pairs can communicate), sharing one vertex set.
//!
//! **Lattice** (the paper's graph). Vertices sit on a square lattice of `spacing_cells`: one
//! per `spacing × spacing` block, at the block's centre cell when that is passable,
//! otherwise at the block's passable cell nearest the centre (ties: lowest index), and none
//! when the block has no passable cell. `G_move` joins vertices of neighbouring blocks
//! (8-neighbourhood) whose straight segment is collision free under [`crate::los`],
//! weighted by Euclidean length in **cells**.
//!
//! **Bridging** (beyond the paper, so the graph keeps the map connected). A lattice does
//! not pass a door narrower than its spacing, nor give a vertex to a pocket whose blocks
//! all snapped elsewhere; on such maps the lattice alone splits one free area into several
//! pieces. After the lattice, [`PlanningGraph::build`] therefore
//! 1. gives every passable cell no vertex can reach (8-connected, no corner cutting — the
//!    movement rule) a vertex: per block holding such cells, the one nearest the block
//!    centre, repeated until every passable cell is reachable from some vertex;
//! 2. when the vertices then form more than one lattice piece, labels every passable cell
//!    with its nearest vertex (a multi-source search, octile lengths) and joins each pair of
//!    vertices from different pieces whose labelled areas touch, weighted by the length of
//!    the path through the touching cells.
//!
//! So `G_move` has exactly one component per free-space component. On a map where the
//! lattice alone already has that, it is the lattice graph unchanged: bridge edges come only
//! between pieces, and are numbered after every lattice edge.
//!
//! `G_comm` joins vertex pairs that satisfy a [`CommModel`]; it is built from each vertex's
//! *visible set* (one shadowcast per vertex, [`crate::visibility`]) for line-of-sight models
//! and from the blocks within range otherwise, never by testing all `O(V²)` pairs.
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
const UNREACHED: u32 = u32::MAX;
/// Octile move costs of the bridging search, in units of 1/70 cell (99/70 ≈ √2, within
/// 5·10⁻⁵), as in [`crate::distance_field`].
const STRAIGHT: u32 = 70;
const DIAGONAL: u32 = 99;

/// The lattice vertex set and `G_move`.
#[derive(Debug, Clone)]
pub struct PlanningGraph {
    geom: GridGeometry,
    spacing: u32,
    blocks_w: u32,
    blocks_h: u32,
    /// The lattice vertex of each block, or `NO_VERTEX`.
    block_vertex: Vec<u32>,
    /// Vertices added by bridging as `(block, vertex)`, ascending.
    extra: Vec<(u32, u32)>,
    /// One bit per cell: whether a vertex stands on it, so [`Self::vertex_at`] answers the
    /// common "no" (it is asked for every cell of a visible set) with one load.
    vertex_bits: Vec<u64>,
    /// `G_move`: node weight = the vertex's cell, edge weight = length in cells.
    g_move: UnGraph<Cell, f64>,
    bridging: Bridging,
}

/// What bridging added to the lattice (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Bridging {
    /// Vertices of the lattice (ids `0..lattice_vertices`).
    pub lattice_vertices: usize,
    /// Edges of the lattice (edge indices `0..lattice_edges`).
    pub lattice_edges: usize,
    /// Connected components of the lattice graph alone.
    pub lattice_components: usize,
    /// Vertices added for passable cells no lattice vertex reaches.
    pub added_vertices: usize,
    /// Edges added between lattice pieces.
    pub bridge_edges: usize,
    /// Connected components of `G_move`: the free-space components.
    pub components: usize,
}

impl Bridging {
    /// Whether the lattice alone did not keep the free space connected.
    pub fn was_needed(&self) -> bool {
        self.added_vertices > 0 || self.bridge_edges > 0
    }
}

/// Reusable buffers for graph queries on one grid.
#[derive(Debug, Clone, Default)]
pub struct GraphScratch {
    pub(crate) fov: FovScratch,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

impl PlanningGraph {
    /// Builds the vertex set and `G_move` over cells where `passable` holds: the lattice,
    /// then the bridging of the module docs.
    ///
    /// # Complexity
    /// `O(map + V · spacing)`: one pass over the cells of each block to snap its vertex, at
    /// most four straight-line checks of length `O(spacing)` per vertex, one read of
    /// `passable` per cell, and one pass over the passable cells: a flood fill when the
    /// lattice is one piece, the nearest-vertex search when it is split.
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
        let mut graph = Self {
            geom: *geom,
            spacing: s,
            blocks_w,
            blocks_h,
            block_vertex,
            extra: Vec::new(),
            vertex_bits: Vec::new(),
            g_move,
            bridging: Bridging::default(),
        };
        graph.bridge(&passable);
        let mut bits = vec![0u64; geom.len().div_ceil(64)];
        for &c in graph.g_move.node_weights() {
            let i = geom.idx(c);
            bits[i / 64] |= 1 << (i % 64);
        }
        graph.vertex_bits = bits;
        graph
    }

    /// Bridging (module docs): adds vertices for unreached passable cells (into
    /// `self.extra`) and edges between lattice pieces.
    fn bridge(&mut self, passable: &impl Fn(usize) -> bool) {
        let geom = self.geom;
        let w = geom.width() as usize;
        let lattice_vertices = self.g_move.node_count();
        let lattice_edges = self.g_move.edge_count();
        let lattice_labels = self.component_labels();
        let lattice_components =
            lattice_labels.iter().enumerate().filter(|&(v, &l)| l as usize == v).count();
        // One read of the predicate per cell; the passes below use the mask.
        let free: Vec<bool> = (0..geom.len()).map(passable).collect();
        let cells_of = |g: &Self, vs: std::ops::Range<usize>| -> Vec<(u32, usize)> {
            vs.map(|v| (v as u32, geom.idx(g.cell(v as u32)))).collect()
        };
        // What the lattice reaches. A split lattice needs the nearest-vertex labels anyway,
        // and that search reaches the same cells; otherwise a flood fill is enough (under
        // the movement rule reachability is 4-connectivity: a legal diagonal move has both
        // corner cells free, so its ends are also joined through either of them).
        let mut search = OwnerSearch::new();
        let mut seen = Vec::new();
        let lattice_cells = cells_of(self, 0..lattice_vertices);
        if lattice_components > 1 {
            search.extend(w, &free, &lattice_cells);
        } else {
            seen = vec![false; geom.len()];
            let starts: Vec<usize> = lattice_cells.iter().map(|&(_, i)| i).collect();
            flood4(w, &free, &starts, &mut seen);
        }
        let reached = |search: &OwnerSearch, seen: &[bool], i: usize| {
            search.is_reached(i) || seen.get(i).copied().unwrap_or(false)
        };
        // 1. Vertices for what no vertex reaches, one per block and round. Each round's
        // cells are cut off from everything reached before, so extending the search from
        // them keeps its labels nearest-vertex labels.
        let mut unreached: Vec<u32> = (0..geom.len() as u32)
            .filter(|&i| free[i as usize] && !reached(&search, &seen, i as usize))
            .collect();
        while !unreached.is_empty() {
            let mut keyed: Vec<(u32, i64, u32)> = unreached
                .iter()
                .map(|&i| {
                    let c = geom.cell(i as usize);
                    let b = self.block_of(c);
                    (b, c.dist2_cells(self.block_centre(b)), i)
                })
                .collect();
            keyed.sort_unstable();
            keyed.dedup_by_key(|e| e.0);
            let first = self.g_move.node_count();
            for &(b, _, i) in &keyed {
                let v = self.g_move.add_node(geom.cell(i as usize)).index() as u32;
                self.extra.push((b, v));
            }
            let new = cells_of(self, first..self.g_move.node_count());
            search.extend(w, &free, &new);
            unreached.retain(|&i| !search.is_reached(i as usize));
        }
        self.extra.sort_unstable();
        // 2. Edges between pieces (each added vertex is a piece of its own): every pair of
        // vertices from different pieces whose nearest-vertex areas touch, at the shortest
        // path through the touching cells. The search covers every cell of a split lattice
        // and every cell of the pockets; a single lattice piece has nothing to bridge.
        let piece = |v: u32| {
            if (v as usize) < lattice_vertices { lattice_labels[v as usize] } else { v }
        };
        let mut bridges: Vec<(u32, u32, u32)> = Vec::new();
        for &u in &search.reached {
            let u = u as usize;
            let x = u % w;
            let ou = search.owner[u];
            // Each touching pair once: the moves to E, S, SE and SW.
            let e = x + 1 < w && free[u + 1];
            let west = x > 0 && free[u - 1];
            let s = u + w < free.len() && free[u + w];
            let moves = [
                (e, u + 1, STRAIGHT),
                (s, u + w, STRAIGHT),
                (e && s && free[u + w + 1], u + w + 1, DIAGONAL),
                (west && s && free[u + w - 1], u + w - 1, DIAGONAL),
            ];
            for (legal, v, cost) in moves {
                if !legal {
                    continue;
                }
                let ov = search.owner[v];
                if piece(ou) != piece(ov) {
                    let units = search.dist[u] + cost + search.dist[v];
                    bridges.push((ou.min(ov), ou.max(ov), units));
                }
            }
        }
        bridges.sort_unstable();
        bridges.dedup_by_key(|e| (e.0, e.1));
        for &(a, b, units) in &bridges {
            self.g_move.add_edge(
                NodeIndex::new(a as usize),
                NodeIndex::new(b as usize),
                f64::from(units) / f64::from(STRAIGHT),
            );
        }
        let labels = self.component_labels();
        self.bridging = Bridging {
            lattice_vertices,
            lattice_edges,
            lattice_components,
            added_vertices: self.extra.len(),
            bridge_edges: bridges.len(),
            components: labels.iter().enumerate().filter(|&(v, &l)| l as usize == v).count(),
        };
    }

    /// The block holding `cell` (which must be inside the grid).
    #[inline]
    fn block_of(&self, cell: Cell) -> u32 {
        (cell.y as u32 / self.spacing) * self.blocks_w + cell.x as u32 / self.spacing
    }

    /// The centre cell of block `b`, as the lattice snaps to it.
    fn block_centre(&self, b: u32) -> Cell {
        let (bx, by) = (b % self.blocks_w, b / self.blocks_w);
        let s = self.spacing;
        let (x0, y0) = (bx * s, by * s);
        let x1 = ((bx + 1) * s).min(self.geom.width());
        let y1 = ((by + 1) * s).min(self.geom.height());
        Cell::new(((x0 + x1 - 1) / 2) as i32, ((y0 + y1 - 1) / 2) as i32)
    }

    /// The vertices in block `b`, ascending: its lattice vertex, then any added ones.
    #[inline]
    fn block_vertices(&self, b: usize) -> impl Iterator<Item = u32> + '_ {
        let primary = Some(self.block_vertex[b]).filter(|&v| v != NO_VERTEX);
        let extra: &[(u32, u32)] = if self.extra.is_empty() {
            &[]
        } else {
            let lo = self.extra.partition_point(|e| (e.0 as usize) < b);
            let hi = lo + self.extra[lo..].partition_point(|e| e.0 as usize == b);
            &self.extra[lo..hi]
        };
        primary.into_iter().chain(extra.iter().map(|e| e.1))
    }

    /// What bridging added to the lattice.
    pub fn bridging(&self) -> Bridging {
        self.bridging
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
        let i = self.geom.idx(cell);
        if self.vertex_bits[i / 64] & (1 << (i % 64)) == 0 {
            return None;
        }
        let b = self.block_of(cell) as usize;
        self.block_vertices(b).find(|&v| self.cell(v) == cell)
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
                    let b = (y as u32 * self.blocks_w + x as u32) as usize;
                    for v in self.block_vertices(b) {
                        if !accept(v) {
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
            debug_assert!(bx < i64::from(self.blocks_w) && by < i64::from(self.blocks_h));
            for y in (by - rb).max(0)..=(by + rb).min(i64::from(self.blocks_h) - 1) {
                for x in (bx - rb).max(0)..=(bx + rb).min(i64::from(self.blocks_w) - 1) {
                    let b = (y as u32 * self.blocks_w + x as u32) as usize;
                    for u in self.block_vertices(b) {
                        if u != v && model.in_comms(origin, self.cell(u), res, blocked) {
                            out.push(u);
                        }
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

/// Marks in `seen` every cell of `free` 4-connected to `starts` (which are free).
fn flood4(width: usize, free: &[bool], starts: &[usize], seen: &mut [bool]) {
    let len = free.len();
    let mut stack: Vec<u32> = Vec::new();
    for &s in starts {
        if !seen[s] {
            seen[s] = true;
            stack.push(s as u32);
        }
    }
    while let Some(u) = stack.pop() {
        let u = u as usize;
        let x = u % width;
        let mut visit = |v: usize| {
            if free[v] && !seen[v] {
                seen[v] = true;
                stack.push(v as u32);
            }
        };
        if x + 1 < width {
            visit(u + 1);
        }
        if x > 0 {
            visit(u - 1);
        }
        if u + width < len {
            visit(u + width);
        }
        if u >= width {
            visit(u - width);
        }
    }
}

/// Multi-source search over the cells of `free` (8-connected, no corner cutting, octile
/// costs in [`STRAIGHT`]/[`DIAGONAL`] units) that labels each cell with the vertex it was
/// reached from. With only two move costs, two FIFO queues replace the heap (as in
/// [`crate::distance_field`]): keys pushed with the same cost arrive in nondecreasing order.
/// Ties go to the vertex that reached the cell first, so the labels depend only on the
/// inputs.
struct OwnerSearch {
    dist: Vec<u32>,
    owner: Vec<u32>,
    /// Every cell reached, in the order it was first reached.
    reached: Vec<u32>,
    straight: Vec<(u32, u32)>,
    diagonal: Vec<(u32, u32)>,
}

impl OwnerSearch {
    /// An empty search; its buffers are allocated by the first [`Self::extend`].
    fn new() -> Self {
        Self {
            dist: Vec::new(),
            owner: Vec::new(),
            reached: Vec::new(),
            straight: Vec::new(),
            diagonal: Vec::new(),
        }
    }

    /// Whether cell `i` has been reached.
    fn is_reached(&self, i: usize) -> bool {
        self.dist.get(i).is_some_and(|&d| d != UNREACHED)
    }

    /// Searches from `sources` (`(vertex, cell)`, cells in `free` and not reached yet) at
    /// distance 0, over cells not reached before.
    fn extend(&mut self, width: usize, free: &[bool], sources: &[(u32, usize)]) {
        let len = free.len();
        if self.dist.is_empty() {
            self.dist = vec![UNREACHED; len];
            self.owner = vec![NO_VERTEX; len];
        }
        let Self { dist, owner, reached, straight, diagonal } = self;
        straight.clear();
        diagonal.clear();
        for &(v, i) in sources {
            reached.push(i as u32);
            dist[i] = 0;
            owner[i] = v;
            straight.push((0, i as u32));
        }
        let (mut hs, mut hd) = (0, 0);
        loop {
            let a = straight.get(hs).map_or(u32::MAX, |e| e.0);
            let b = diagonal.get(hd).map_or(u32::MAX, |e| e.0);
            let (d, u) = if a == u32::MAX && b == u32::MAX {
                break;
            } else if a <= b {
                hs += 1;
                straight[hs - 1]
            } else {
                hd += 1;
                diagonal[hd - 1]
            };
            let u = u as usize;
            if dist[u] != d {
                continue;
            }
            let o = owner[u];
            let x = u % width;
            let e = x + 1 < width && free[u + 1];
            let wst = x > 0 && free[u - 1];
            let n = u >= width && free[u - width];
            let s = u + width < len && free[u + width];
            let mut relax = |v: usize, cost: u32, queue: &mut Vec<(u32, u32)>| {
                let nd = d + cost;
                if nd < dist[v] {
                    if dist[v] == UNREACHED {
                        reached.push(v as u32);
                    }
                    dist[v] = nd;
                    owner[v] = o;
                    queue.push((nd, v as u32));
                }
            };
            if e {
                relax(u + 1, STRAIGHT, straight);
            }
            if wst {
                relax(u - 1, STRAIGHT, straight);
            }
            if s {
                relax(u + width, STRAIGHT, straight);
            }
            if n {
                relax(u - width, STRAIGHT, straight);
            }
            if e && s && free[u + width + 1] {
                relax(u + width + 1, DIAGONAL, diagonal);
            }
            if wst && s && free[u + width - 1] {
                relax(u + width - 1, DIAGONAL, diagonal);
            }
            if wst && n && free[u - width - 1] {
                relax(u - width - 1, DIAGONAL, diagonal);
            }
            if e && n && free[u - width + 1] {
                relax(u - width + 1, DIAGONAL, diagonal);
            }
        }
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

    /// The property bridging guarantees: one `G_move` component per free-space component,
    /// every vertex on a free cell, and no edge between two free components.
    pub(crate) fn assert_keeps_the_map_connected(
        geom: &GridGeometry,
        free: &[bool],
        spacing: u32,
        what: &str,
    ) -> PlanningGraph {
        let g = PlanningGraph::build(geom, |i| free[i], spacing);
        let (cell_comp, free_count) = crate::grid::free_component_labels(geom, free);
        let labels = g.component_labels();
        // Free component of each graph component, and graph component of each free one.
        let mut free_of = std::collections::BTreeMap::new();
        let mut graph_of = std::collections::BTreeMap::new();
        for v in 0..g.vertex_count() as u32 {
            let i = geom.idx(g.cell(v));
            assert!(free[i], "{what}: vertex {v} on a blocked cell");
            assert_eq!(g.vertex_at(g.cell(v)), Some(v), "{what}: vertex_at");
            let fc = cell_comp[i];
            assert_eq!(*free_of.entry(labels[v as usize]).or_insert(fc), fc, "{what}: edge across");
            let gc = labels[v as usize];
            assert_eq!(*graph_of.entry(fc).or_insert(gc), gc, "{what}: split free area");
        }
        assert_eq!(graph_of.len(), free_count, "{what}: a free component has no vertex");
        assert_eq!(g.bridging().components, free_count, "{what}");
        for e in g.g_move().edge_indices() {
            let w = g.g_move()[e];
            let (a, b) = g.g_move().edge_endpoints(e).unwrap();
            // No edge is shorter than the straight line between its ends.
            assert!(w + 1e-9 >= g.g_move()[a].dist_cells(g.g_move()[b]) * (1.0 - 6e-5), "{what}");
        }
        g
    }

    fn ascii_free(map: &str) -> (GridGeometry, Vec<bool>) {
        let m = crate::formats::ascii::parse(map).unwrap();
        let geom = *m.truth.geometry();
        let free = (0..geom.len()).map(|i| m.truth.at(i) == crate::grid::Truth::Free).collect();
        (geom, free)
    }

    #[test]
    fn bridging_passes_doors_narrower_than_the_lattice() {
        // Two rooms joined by a one-cell door at (7, 3): the 5-cell lattice's straight edges
        // cannot pass it.
        let (geom, free) = ascii_free(
            "
            ###############
            #......#......#
            #......#......#
            #.............#
            #......#......#
            #......#......#
            ###############
            ",
        );
        let plain = {
            // The lattice alone, for comparison: two pieces.
            let g = PlanningGraph::build(&geom, |i| free[i], 5);
            g.bridging()
        };
        assert_eq!(plain.lattice_components, 2);
        let g = assert_keeps_the_map_connected(&geom, &free, 5, "door");
        let b = g.bridging();
        assert!(b.bridge_edges >= 1 && b.added_vertices == 0, "{b:?}");
        assert_eq!(b.lattice_edges + b.bridge_edges, g.g_move().edge_count());
        // The bridge is the path through the door, longer than the straight line.
        let e = petgraph::graph::EdgeIndex::new(b.lattice_edges);
        let (u, v) = g.g_move().edge_endpoints(e).unwrap();
        let (cu, cv) = (g.g_move()[u], g.g_move()[v]);
        assert!(cu.x < 7 && cv.x > 7 || cv.x < 7 && cu.x > 7, "{cu:?} {cv:?}");
        assert!(g.g_move()[e] > cu.dist_cells(cv));
    }

    #[test]
    fn pockets_without_a_vertex_get_one() {
        // The pocket at x = 8, rows 1..2, shares its block with the room; the block's
        // centre (7, 2) is a wall, and the room's (6, 2) wins the tie with the pocket's
        // (8, 2) by index, so the lattice gives the pocket no vertex.
        let (geom, free) = ascii_free(
            "
            ##########
            #......#.#
            #......#.#
            #......###
            #......###
            ##########
            ",
        );
        let g = assert_keeps_the_map_connected(&geom, &free, 5, "pocket");
        assert!(g.bridging().added_vertices >= 1, "{:?}", g.bridging());
        assert_eq!(g.bridging().components, 2);
        let extra = g.bridging().lattice_vertices as u32;
        assert_eq!(g.bridging().lattice_components, 1, "block (1, 0) snapped into the room");
        assert_eq!(g.cell(extra), Cell::new(8, 2), "the pocket cell nearest the centre");
        assert_eq!(g.vertex_at(Cell::new(8, 2)), Some(extra));
        assert_eq!(g.nearest_vertex([8.0, 1.0]), Some(extra));
    }

    #[test]
    fn random_maps_keep_their_components_at_every_spacing() {
        let mut s = 99u64;
        for case in 0..12 {
            let (w, h) = (20 + case * 3, 15 + case * 2);
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let free: Vec<bool> = (0..w * h)
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    s % 100 >= 30 + case as u64 * 3
                })
                .collect();
            for spacing in [1, 2, 3, 5, 8] {
                assert_keeps_the_map_connected(
                    &geom,
                    &free,
                    spacing,
                    &format!("case {case} spacing {spacing}"),
                );
            }
        }
    }

    #[test]
    fn shipped_maps_keep_their_components_and_their_lattice() {
        for (name, text) in [
            ("maze", include_str!("../../../maps/maze.map")),
            ("tunnels", include_str!("../../../maps/tunnels.map")),
            ("tunnels_modified", include_str!("../../../maps/tunnels_modified.map")),
            ("urban", include_str!("../../../maps/urban.map")),
        ] {
            let truth = crate::formats::movingai::parse(text).unwrap();
            let free: Vec<bool> =
                (0..truth.len()).map(|i| truth.at(i) == crate::grid::Truth::Free).collect();
            let g = assert_keeps_the_map_connected(truth.geometry(), &free, 5, name);
            // The shipped configs' 5 m lattice connects each of them on its own, so their
            // graphs are the paper's lattice graphs.
            assert!(!g.bridging().was_needed(), "{name}: {:?}", g.bridging());
        }
    }
}
