//! The `tunnels` map (a tree-like tunnel network, paper Fig. 2b, 500 m x 350 m) and
//! `tunnels_modified` (the same network with added cross-connections, Fig. 2c).
//!
//! **Tunnels.** Junctions are scattered by dart throwing (a minimum spacing, so they cover the
//! map evenly), joined by their Euclidean minimum spanning tree — a tree, so every junction
//! between two parts of the map is a bottleneck — plus a couple of short local loops. Each
//! link is carved as a winding tunnel: recursive midpoint displacement of the straight link,
//! smoothed by Chaikin corner cutting, swept with a round brush of a width drawn per tunnel. A
//! few junctions become wider chambers. This is the shape of the CMU SubT tunnel world the
//! paper uses: narrow winding passages, limited sight lines, few alternatives.
//!
//! **Modified tunnels.** The same carving, then [`connections`] adds links chosen to be
//! short in space but long through the network (largest detour ratio first, spread apart),
//! each creating a loop between regions that were far apart. The original tunnels are carved
//! first and the clean-up only ever keeps a superset, so every free cell of `tunnels` is free
//! in `tunnels_modified`.
//!
//! Geometry is integer throughout (squared lengths, exact segment tests in `i64`/`i128`).
//! The paper's exact maps are not public; this reproduces their scale and structure.

use super::geometry::{point_segment_at_least, segments_at_least, segments_touch};
use super::raster::{Brush, Canvas};
use super::{GenRng, MAP_SIDE_RANGE, MapGenError, check_order, check_range, isqrt};
use crate::grid::{Cell, TruthGrid};
use serde::{Deserialize, Serialize};

const NAME: &str = "tunnels";
const NAME_MOD: &str = "tunnels_modified";

/// Parameters of the tunnel-network generator. `Default` is the shipped `tunnels` map.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TunnelsParams {
    /// Seed of the ChaCha8 random stream (stream 0; the modified map's connections use
    /// stream 1 of the same seed). Default 350.
    pub seed: u64,
    /// Map width in cells (= metres), 16..=8192. Default 500.
    pub width_m: u32,
    /// Map height in cells (= metres), 16..=8192. Default 350.
    pub height_m: u32,
    /// Minimum distance between two junctions (tunnel ends, bends and crossings), metres,
    /// at least 8. Default 40.
    pub junction_spacing_m: u32,
    /// Minimum distance of a junction from the map edge, metres. Default 14.
    pub junction_margin_m: u32,
    /// Candidate positions tried when scattering junctions (dart throwing); more tries pack
    /// junctions closer to the spacing. Default 3000.
    pub junction_attempts: u32,
    /// Short loops added to the spanning tree (each closes the smallest cycle of at least
    /// twice its link's length). Default 2.
    pub local_loops: u32,
    /// Longest link of a local loop, metres. Default 80.
    pub local_loop_max_m: u32,
    /// Narrowest tunnel, metres, at least 3. Each tunnel gets one width in
    /// `tunnel_width_min_m..=tunnel_width_max_m`. Default 4.
    pub tunnel_width_min_m: u32,
    /// Widest tunnel, metres. Default 8.
    pub tunnel_width_max_m: u32,
    /// Winding: each midpoint-displacement step moves the midpoint sideways by up to this
    /// share of the segment's length, percent, 0..=40. Default 12.
    pub wiggle_percent: u32,
    /// Segments shorter than this are not displaced further, metres, at least 2. Default 20.
    pub wiggle_segment_m: u32,
    /// Number of junctions (of three or more tunnels) widened into chambers. Default 5.
    pub chamber_count: u32,
    /// Smallest chamber diameter, metres. Default 12.
    pub chamber_width_min_m: u32,
    /// Largest chamber diameter, metres. Default 18.
    pub chamber_width_max_m: u32,
    /// An added link (local loop or cross-connection) keeps at least this distance from
    /// junctions and tunnels it does not join, centre line to centre line, metres. Default 20.
    pub clearance_m: u32,
    /// Rock islands smaller than this many cells are carving debris and are removed.
    /// Default 200.
    pub min_pillar_cells: u32,
}

impl Default for TunnelsParams {
    fn default() -> Self {
        Self {
            seed: 350,
            width_m: 500,
            height_m: 350,
            junction_spacing_m: 40,
            junction_margin_m: 14,
            junction_attempts: 3000,
            local_loops: 2,
            local_loop_max_m: 80,
            tunnel_width_min_m: 4,
            tunnel_width_max_m: 8,
            wiggle_percent: 12,
            wiggle_segment_m: 20,
            chamber_count: 5,
            chamber_width_min_m: 12,
            chamber_width_max_m: 18,
            clearance_m: 20,
            min_pillar_cells: 200,
        }
    }
}

impl TunnelsParams {
    /// The shipped tunnels' parameters for a `width_m` x `height_m` map
    /// ([`super::AreaScale`]): the junction tries, local loops and chambers scale with the
    /// area, so the junction density stays; tunnel and chamber widths, the junction spacing
    /// and the clearance stay. The edge margin shrinks only where the map is too small for
    /// it. The shipped size gives [`Default`].
    pub fn scaled_to(width_m: u32, height_m: u32) -> Self {
        let d = Self::default();
        let k = super::AreaScale::new((d.width_m, d.height_m), width_m, height_m);
        let max_margin = (width_m.min(height_m).max(3) - 1) / 2;
        Self {
            width_m,
            height_m,
            junction_margin_m: d.junction_margin_m.min(max_margin).max(1),
            junction_attempts: k.count(d.junction_attempts, 100),
            local_loops: k.count(d.local_loops, 0),
            chamber_count: k.count(d.chamber_count, 0),
            ..d
        }
    }

    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`MapGenError::BadParam`] naming the first field at fault.
    pub fn validate(&self) -> Result<(), MapGenError> {
        let (lo, hi) = MAP_SIDE_RANGE;
        check_range(NAME, "width_m", self.width_m, lo, hi)?;
        check_range(NAME, "height_m", self.height_m, lo, hi)?;
        check_range(NAME, "junction_spacing_m", self.junction_spacing_m, 8, hi)?;
        let max_margin = (self.width_m.min(self.height_m) - 1) / 2;
        check_range(NAME, "junction_margin_m", self.junction_margin_m, 1, max_margin)?;
        check_range(NAME, "junction_attempts", self.junction_attempts, 1, 1_000_000)?;
        check_range(NAME, "local_loops", self.local_loops, 0, 1000)?;
        check_range(NAME, "local_loop_max_m", self.local_loop_max_m, 0, hi)?;
        check_range(NAME, "tunnel_width_min_m", self.tunnel_width_min_m, 3, 100)?;
        check_order(NAME, "tunnel_width_max_m", self.tunnel_width_min_m, self.tunnel_width_max_m)?;
        check_range(NAME, "wiggle_percent", self.wiggle_percent, 0, 40)?;
        check_range(NAME, "wiggle_segment_m", self.wiggle_segment_m, 2, hi)?;
        check_range(NAME, "chamber_count", self.chamber_count, 0, 10_000)?;
        check_range(NAME, "chamber_width_min_m", self.chamber_width_min_m, 3, 1000)?;
        check_order(
            NAME,
            "chamber_width_max_m",
            self.chamber_width_min_m,
            self.chamber_width_max_m,
        )?;
        check_range(NAME, "clearance_m", self.clearance_m, 0, hi)?;
        Ok(())
    }
}

/// Parameters of the modified tunnel network. `Default` is the shipped `tunnels_modified`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TunnelsModifiedParams {
    /// The original network, carved unchanged first. Default: the shipped `tunnels`.
    pub base: TunnelsParams,
    /// Cross-connections to add, at least 1; each closes a loop. Default 5.
    pub connection_count: u32,
    /// Longest straight-line span of a connection, metres. Default 130.
    pub connection_max_length_m: u32,
    /// Width of a connection tunnel, metres, at least 3. Default 6.
    pub connection_width_m: u32,
    /// Winding of a connection (as [`TunnelsParams::wiggle_percent`]), percent, 0..=40.
    /// Default 10.
    pub connection_wiggle_percent: u32,
    /// Minimum distance between the ends of two different connections, metres, so that the
    /// connections spread over the map. Default 80.
    pub connection_separation_m: u32,
}

impl Default for TunnelsModifiedParams {
    fn default() -> Self {
        Self {
            base: TunnelsParams::default(),
            connection_count: 5,
            connection_max_length_m: 130,
            connection_width_m: 6,
            connection_wiggle_percent: 10,
            connection_separation_m: 80,
        }
    }
}

impl TunnelsModifiedParams {
    /// The shipped modified tunnels' parameters for a `width_m` x `height_m` map: the base
    /// network as [`TunnelsParams::scaled_to`] and the number of connections with the area
    /// (at least one), so their density stays; their width, longest span and separation
    /// stay. The shipped size gives [`Default`].
    pub fn scaled_to(width_m: u32, height_m: u32) -> Self {
        let d = Self::default();
        let k = super::AreaScale::new((d.base.width_m, d.base.height_m), width_m, height_m);
        Self {
            base: TunnelsParams::scaled_to(width_m, height_m),
            connection_count: k.count(d.connection_count, 1),
            ..d
        }
    }

    /// Checks every field (and the base network's) against its documented range.
    ///
    /// # Errors
    /// [`MapGenError::BadParam`] naming the first field at fault.
    pub fn validate(&self) -> Result<(), MapGenError> {
        self.base.validate()?;
        let hi = MAP_SIDE_RANGE.1;
        check_range(NAME_MOD, "connection_count", self.connection_count, 1, 1000)?;
        check_range(NAME_MOD, "connection_max_length_m", self.connection_max_length_m, 1, hi)?;
        check_range(NAME_MOD, "connection_width_m", self.connection_width_m, 3, 100)?;
        check_range(NAME_MOD, "connection_wiggle_percent", self.connection_wiggle_percent, 0, 40)?;
        check_range(NAME_MOD, "connection_separation_m", self.connection_separation_m, 0, hi)?;
        Ok(())
    }
}

/// One tunnel added by [`generate_modified`]: it joins junction `from` to junction `to`
/// (both free in the original map) through rock, closing a loop.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Connection {
    /// The junction it starts at (a cell of the original network's centre lines).
    pub from: Cell,
    /// The junction it ends at.
    pub to: Cell,
    /// Straight-line distance between the ends, metres (rounded down).
    pub span_m: u32,
    /// Path length between the ends through the network before this connection, metres,
    /// along the straight centre lines (rounded down): how far apart the two ends were.
    pub detour_m: u32,
    /// Tunnel width, metres.
    pub width_m: u32,
    /// The carved centre line, `from` first and `to` last.
    pub waypoints: Vec<Cell>,
}

/// Generates the original tunnel network.
///
/// # Errors
/// [`MapGenError::BadParam`] for parameters outside their documented ranges;
/// [`MapGenError::Empty`] if no area at least 3 cells wide survives the clean-up.
///
/// # Complexity
/// `O(W·H + J·A + J³)` for a `W` x `H` map, `J` junctions and `A` dart-throwing attempts
/// (the `J³` is an all-pairs network distance per added loop; `J` is about 80 by default).
pub fn generate(p: &TunnelsParams) -> Result<TruthGrid, MapGenError> {
    p.validate()?;
    let (_, canvas) = carve_base(p);
    canvas.finish(1, p.min_pillar_cells as usize)
}

/// Generates the modified tunnel network: [`generate`]'s tunnels plus [`connections`].
///
/// # Errors
/// [`MapGenError::BadParam`] for parameters outside their documented ranges, or naming
/// `connection_count` when fewer connections than asked fit the clearance rules.
///
/// # Complexity
/// As [`generate`], plus `O(C·J³)` for `C` connections.
pub fn generate_modified(p: &TunnelsModifiedParams) -> Result<TruthGrid, MapGenError> {
    Ok(build_modified(p)?.0)
}

/// The cross-connections [`generate_modified`] adds, in the order it adds them.
///
/// # Errors
/// As [`generate_modified`].
pub fn connections(p: &TunnelsModifiedParams) -> Result<Vec<Connection>, MapGenError> {
    Ok(build_modified(p)?.1)
}

fn build_modified(p: &TunnelsModifiedParams) -> Result<(TruthGrid, Vec<Connection>), MapGenError> {
    p.validate()?;
    let b = &p.base;
    let (mut net, mut canvas) = carve_base(b);
    // A separate stream: the connections never shift the original network's draws.
    let mut rng = GenRng::new(b.seed, 1);
    let brush = Brush::disc(p.connection_width_m);
    let sep2 = i64::from(p.connection_separation_m).pow(2);
    let max2 = i64::from(p.connection_max_length_m).pow(2);
    let mut added: Vec<Connection> = Vec::new();
    for _ in 0..p.connection_count {
        let ends_free = |a: Cell| {
            added.iter().all(|c| a.dist2_cells(c.from) >= sep2 && a.dist2_cells(c.to) >= sep2)
        };
        let pick = net.best_link(b.clearance_m, max2, Pick::LongestDetour, |a, bb| {
            ends_free(a) && ends_free(bb)
        });
        let Some((i, j, detour)) = pick else {
            return Err(MapGenError::BadParam {
                generator: NAME_MOD,
                field: "connection_count",
                reason: format!(
                    "only {} connections fit the clearance and separation rules",
                    added.len()
                ),
            });
        };
        let (from, to) = (net.nodes[i], net.nodes[j]);
        let waypoints =
            winding_path(&mut rng, from, to, p.connection_wiggle_percent, b.wiggle_segment_m, b);
        canvas.carve_polyline(&waypoints, &brush);
        net.edges.push((i, j));
        added.push(Connection {
            from,
            to,
            span_m: isqrt(from.dist2_cells(to)) as u32,
            detour_m: detour as u32,
            width_m: p.connection_width_m,
            waypoints,
        });
    }
    Ok((canvas.finish(1, b.min_pillar_cells as usize)?, added))
}

/// The junction graph: junction cells and the links between them (by index).
#[derive(Clone, Debug)]
struct Network {
    nodes: Vec<Cell>,
    edges: Vec<(usize, usize)>,
}

/// Which admissible link [`Network::best_link`] prefers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pick {
    /// The smallest detour ratio of at least 2: a tight local loop.
    ShortestLoop,
    /// The largest detour ratio: a shortcut between distant parts of the network.
    LongestDetour,
}

/// Scatters junctions, links them, carves the tunnels and chambers. Uses stream 0 of the
/// seed, in a fixed order of draws.
fn carve_base(p: &TunnelsParams) -> (Network, Canvas) {
    let mut rng = GenRng::new(p.seed, 0);
    let nodes = scatter(&mut rng, p);
    let mut net = Network { edges: spanning_tree(&nodes), nodes };
    let max2 = i64::from(p.local_loop_max_m).pow(2);
    for _ in 0..p.local_loops {
        match net.best_link(p.clearance_m, max2, Pick::ShortestLoop, |_, _| true) {
            Some((i, j, _)) => net.edges.push((i, j)),
            None => break,
        }
    }

    let mut canvas = Canvas::new(p.width_m, p.height_m);
    for &(i, j) in &net.edges {
        let width = rng.range(p.tunnel_width_min_m as i32, p.tunnel_width_max_m as i32);
        let path = winding_path(
            &mut rng,
            net.nodes[i],
            net.nodes[j],
            p.wiggle_percent,
            p.wiggle_segment_m,
            p,
        );
        canvas.carve_polyline(&path, &Brush::disc(width as u32));
    }

    // Chambers at junctions of three or more tunnels, drawn without replacement.
    let mut degree = vec![0u32; net.nodes.len()];
    for &(i, j) in &net.edges {
        degree[i] += 1;
        degree[j] += 1;
    }
    let mut hubs: Vec<usize> = (0..net.nodes.len()).filter(|&n| degree[n] >= 3).collect();
    for _ in 0..p.chamber_count.min(hubs.len() as u32) {
        let k = rng.below(hubs.len() as u32) as usize;
        let hub = hubs.swap_remove(k);
        let width = rng.range(p.chamber_width_min_m as i32, p.chamber_width_max_m as i32);
        canvas.stamp(net.nodes[hub], &Brush::disc(width as u32));
    }
    (net, canvas)
}

/// Dart throwing: accept a uniformly drawn candidate when it keeps `junction_spacing_m`
/// from every junction accepted so far.
fn scatter(rng: &mut GenRng, p: &TunnelsParams) -> Vec<Cell> {
    let m = p.junction_margin_m as i32;
    let (x_hi, y_hi) = (p.width_m as i32 - 1 - m, p.height_m as i32 - 1 - m);
    let spacing2 = i64::from(p.junction_spacing_m).pow(2);
    let mut nodes: Vec<Cell> = Vec::new();
    for _ in 0..p.junction_attempts {
        let c = Cell::new(rng.range(m, x_hi), rng.range(m, y_hi));
        if nodes.iter().all(|n| n.dist2_cells(c) >= spacing2) {
            nodes.push(c);
        }
    }
    nodes
}

/// Euclidean minimum spanning tree by Prim's algorithm on exact squared lengths; ties go to
/// the lower index. `O(J²)`.
fn spanning_tree(nodes: &[Cell]) -> Vec<(usize, usize)> {
    let n = nodes.len();
    let mut in_tree = vec![false; n];
    let mut best = vec![(i64::MAX, 0usize); n];
    let mut edges = Vec::with_capacity(n.saturating_sub(1));
    if n == 0 {
        return edges;
    }
    let mut last = 0;
    in_tree[0] = true;
    for _ in 1..n {
        for v in 0..n {
            let d = nodes[last].dist2_cells(nodes[v]);
            if !in_tree[v] && d < best[v].0 {
                best[v] = (d, last);
            }
        }
        let mut pick: Option<usize> = None;
        for v in (0..n).filter(|&v| !in_tree[v]) {
            if pick.is_none_or(|u| best[v].0 < best[u].0) {
                pick = Some(v);
            }
        }
        let Some(v) = pick else { break };
        in_tree[v] = true;
        edges.push((best[v].1, v));
        last = v;
    }
    edges
}

impl Network {
    /// Shortest network distances between all junctions along straight links, metres
    /// (integer lengths, rounded down per link). Floyd–Warshall, `O(J³)`.
    fn distances(&self) -> Vec<i64> {
        let n = self.nodes.len();
        let mut d = vec![i64::MAX / 4; n * n];
        for i in 0..n {
            d[i * n + i] = 0;
        }
        for &(i, j) in &self.edges {
            let len = isqrt(self.nodes[i].dist2_cells(self.nodes[j]));
            d[i * n + j] = d[i * n + j].min(len);
            d[j * n + i] = d[j * n + i].min(len);
        }
        for k in 0..n {
            for i in 0..n {
                let dik = d[i * n + k];
                for j in 0..n {
                    let via = dik + d[k * n + j];
                    if via < d[i * n + j] {
                        d[i * n + j] = via;
                    }
                }
            }
        }
        d
    }

    /// The best new link `(i, j, network distance before it)` under `pick`, among junction
    /// pairs at most `sqrt(max_len2)` apart that are not linked yet, whose straight link keeps
    /// `clearance_m` from every junction and link it does not touch (and does not cross
    /// one), and that `allowed` accepts. Ratios are compared exactly by cross-multiplying;
    /// ties go to the lowest `(i, j)`.
    fn best_link(
        &self,
        clearance_m: u32,
        max_len2: i64,
        pick: Pick,
        allowed: impl Fn(Cell, Cell) -> bool,
    ) -> Option<(usize, usize, i64)> {
        let n = self.nodes.len();
        let dist = self.distances();
        let c = i64::from(clearance_m);
        let mut best: Option<(usize, usize, i64, i64)> = None; // (i, j, network, span)
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (self.nodes[i], self.nodes[j]);
                let len2 = a.dist2_cells(b);
                if len2 > max_len2 || self.edges.iter().any(|&e| e == (i, j) || e == (j, i)) {
                    continue;
                }
                let (net, span) = (dist[i * n + j], isqrt(len2).max(1));
                if pick == Pick::ShortestLoop && net < 2 * span {
                    continue;
                }
                let better = match best {
                    None => true,
                    // net/span vs best_net/best_span, exactly.
                    Some((_, _, bn, bs)) => match pick {
                        Pick::ShortestLoop => net * bs < bn * span,
                        Pick::LongestDetour => net * bs > bn * span,
                    },
                };
                if better && allowed(a, b) && self.clear(i, j, c) {
                    best = Some((i, j, net, span));
                }
            }
        }
        best.map(|(i, j, net, _)| (i, j, net))
    }

    /// Whether the straight link `i`–`j` keeps `c` metres from every other junction and
    /// every link, and crosses none. Links sharing an end are checked at their far end only.
    fn clear(&self, i: usize, j: usize, c: i64) -> bool {
        let (a, b) = (self.nodes[i], self.nodes[j]);
        let nodes_ok = self
            .nodes
            .iter()
            .enumerate()
            .all(|(k, &q)| k == i || k == j || point_segment_at_least(q, a, b, c));
        nodes_ok
            && self.edges.iter().all(|&(u, v)| {
                let (p, q) = (self.nodes[u], self.nodes[v]);
                match (u == i || u == j, v == i || v == j) {
                    (false, false) => {
                        !segments_touch(a, b, p, q) && segments_at_least(a, b, p, q, c)
                    }
                    // Shares an end: the other end of each must keep clear of the other link.
                    (true, false) => {
                        let far = if u == i { b } else { a };
                        point_segment_at_least(far, p, q, c)
                    }
                    (false, true) => {
                        let far = if v == i { b } else { a };
                        point_segment_at_least(far, p, q, c)
                    }
                    (true, true) => true,
                }
            })
    }
}

/// A winding centre line from `a` to `b`: recursive midpoint displacement, then two passes
/// of Chaikin corner cutting. Interior points are kept `junction_margin_m / 2` from the edge.
fn winding_path(
    rng: &mut GenRng,
    a: Cell,
    b: Cell,
    wiggle_percent: u32,
    segment_m: u32,
    p: &TunnelsParams,
) -> Vec<Cell> {
    let m = (p.junction_margin_m / 2) as i32;
    let bounds = (m, m, p.width_m as i32 - 1 - m, p.height_m as i32 - 1 - m);
    let mut pts = vec![a];
    displace(rng, a, b, wiggle_percent as i32, i64::from(segment_m).pow(2), bounds, &mut pts);
    for _ in 0..2 {
        pts = chaikin(&pts);
    }
    pts
}

/// Appends the displaced points after `a` up to and including `b`.
fn displace(
    rng: &mut GenRng,
    a: Cell,
    b: Cell,
    percent: i32,
    min_len2: i64,
    bounds: (i32, i32, i32, i32),
    out: &mut Vec<Cell>,
) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    if a.dist2_cells(b) <= min_len2 || percent == 0 {
        out.push(b);
        return;
    }
    // Sideways by k % of the segment: the perpendicular (-dy, dx) has the segment's length.
    let k = rng.range(-percent, percent);
    let mid = Cell::new(
        ((a.x + b.x) / 2 - dy * k / 100).clamp(bounds.0, bounds.2),
        ((a.y + b.y) / 2 + dx * k / 100).clamp(bounds.1, bounds.3),
    );
    if mid == a || mid == b {
        out.push(b);
        return;
    }
    displace(rng, a, mid, percent, min_len2, bounds, out);
    displace(rng, mid, b, percent, min_len2, bounds, out);
}

/// One pass of Chaikin corner cutting in integers, keeping both ends.
fn chaikin(pts: &[Cell]) -> Vec<Cell> {
    if pts.len() < 3 {
        return pts.to_vec();
    }
    let mut out = Vec::with_capacity(2 * pts.len());
    out.push(pts[0]);
    for w in pts.windows(2) {
        let (p, q) = (w[0], w[1]);
        out.push(Cell::new((3 * p.x + q.x) / 4, (3 * p.y + q.y) / 4));
        out.push(Cell::new((p.x + 3 * q.x) / 4, (p.y + 3 * q.y) / 4));
    }
    out.push(pts[pts.len() - 1]);
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::super::raster::map_stats;
    use super::*;
    use crate::grid::Truth;
    use proptest::prelude::*;

    #[test]
    fn spanning_tree_is_a_tree_of_minimum_length() {
        let nodes = [Cell::new(0, 0), Cell::new(10, 0), Cell::new(0, 7), Cell::new(10, 8)];
        let t = spanning_tree(&nodes);
        assert_eq!(t, vec![(0, 2), (0, 1), (1, 3)]);
    }

    #[test]
    fn shipped_tunnels_are_narrow_and_tree_like() {
        let g = generate(&TunnelsParams::default()).unwrap();
        let s = map_stats(&g);
        let frac = s.free_cells * 100 / g.len();
        assert!((10..=25).contains(&frac), "free share {frac} %");
        assert!(s.loops <= 4, "{} loops: should be nearly a tree", s.loops);
    }

    #[test]
    fn modified_contains_tunnels_and_adds_loops() {
        let p = TunnelsModifiedParams::default();
        let base = generate(&p.base).unwrap();
        let modified = generate_modified(&p).unwrap();
        let conns = connections(&p).unwrap();
        assert!(conns.len() >= 4);
        for (i, (b, m)) in base.cells().iter().zip(modified.cells()).enumerate() {
            assert!(!(*b == Truth::Free && *m != Truth::Free), "cell {i} lost");
        }
        for c in &conns {
            assert!(base.is_free(c.from) && base.is_free(c.to), "{c:?}");
            assert!(c.waypoints.iter().all(|&w| modified.is_free(w)), "{c:?}");
            // It goes through rock of the original map, and is a real shortcut.
            assert!(c.waypoints.iter().any(|&w| !base.is_free(w)), "{c:?}");
            assert!(c.detour_m >= 2 * c.span_m, "{c:?}");
        }
        let (sb, sm) = (map_stats(&base), map_stats(&modified));
        assert!(sm.loops >= sb.loops + conns.len(), "{} -> {} loops", sb.loops, sm.loops);
    }

    #[test]
    fn too_many_connections_is_an_error_naming_the_field() {
        let p = TunnelsModifiedParams { connection_count: 500, ..Default::default() };
        match generate_modified(&p) {
            Err(MapGenError::BadParam { field: "connection_count", .. }) => {}
            other => panic!("got {:?}", other.map(|g| g.free_count())),
        }
        let p = TunnelsParams { tunnel_width_min_m: 2, ..Default::default() };
        assert!(matches!(
            generate(&p),
            Err(MapGenError::BadParam { field: "tunnel_width_min_m", .. })
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4))]
        #[test]
        fn any_seed_gives_a_valid_network(seed in any::<u64>()) {
            let p = TunnelsParams { seed, width_m: 260, height_m: 180, ..Default::default() };
            let s = map_stats(&generate(&p).unwrap());
            prop_assert!(s.closed_border && s.three_wide);
            prop_assert_eq!(s.free_components, 1);
        }
    }
}
