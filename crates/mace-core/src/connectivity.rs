//! Map connectivity metrics of SPEC §9 (paper Sec. V-D): edge current-flow betweenness
//! (Brandes & Fleischer 2005, normalised as networkx), the mean of its top fraction, and the
//! encounter probability `|E_comm| / C(|V|, 2)`.
//!
//! Everything here takes a node count and an edge list; building `G_move` / `G_comm` from a
//! map is the caller's job. Edges have unit conductance (networkx's `weight=None`); weighted
//! and directed graphs are deliberately not supported.
//!
//! # Method
//!
//! Ground one node and factor the remaining `(n−1)×(n−1)` Laplacian block with a Cholesky
//! factorisation that keeps the envelope (profile) of the matrix: lattice-like graphs have a
//! narrow envelope once their nodes are in a good order (row-major or reverse Cuthill–McKee,
//! whichever gives the smaller envelope), so the factor is cheap and solves cost
//! `O(profile)`. Solving against each unit vector gives the grounded inverse `C` with a zero
//! row and column for the grounded node. A unit current from `s` to `t` then puts the current
//! `p_s − p_t` on edge `(u, v)`, where `p = C[u,:] − C[v,:]`; that current does not depend on
//! which node was grounded. The sum `Σ_{s<t} |p_s − p_t|` over all pairs is read off `p`
//! sorted ascending as `Σ_i p_(i) · (2i − n + 1)`.

use std::collections::VecDeque;

/// Why a current-flow betweenness could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConnectivityError {
    /// The graph has fewer than 3 nodes; networkx's normalisation divides by `(n−1)(n−2)`.
    #[error("current-flow betweenness needs at least 3 nodes, the graph has {n_nodes}")]
    TooFewNodes {
        /// Node count given.
        n_nodes: usize,
    },
    /// An edge names a node index `>= n_nodes`.
    #[error("edge {edge_idx} ({u}, {v}) names a node outside 0..{n_nodes}")]
    NodeOutOfRange {
        /// Position of the edge in the input list.
        edge_idx: usize,
        /// First endpoint as given.
        u: usize,
        /// Second endpoint as given.
        v: usize,
        /// Node count given.
        n_nodes: usize,
    },
    /// An edge joins a node to itself; it would carry no current and has no betweenness.
    #[error("edge {edge_idx} is a self-loop on node {node}")]
    SelfLoop {
        /// Position of the edge in the input list.
        edge_idx: usize,
        /// The node.
        node: usize,
    },
    /// Two edges join the same pair of nodes (in either direction). They are rejected rather
    /// than merged: a networkx `Graph` would keep one unit edge, a `MultiGraph` two in
    /// parallel, and a duplicate in a planning graph is more likely a builder bug than intent.
    #[error("edges {first_edge_idx} and {second_edge_idx} both join nodes {u} and {v}")]
    ParallelEdge {
        /// Position of the earlier edge in the input list.
        first_edge_idx: usize,
        /// Position of the later edge in the input list.
        second_edge_idx: usize,
        /// Smaller endpoint.
        u: usize,
        /// Larger endpoint.
        v: usize,
    },
    /// Some node cannot be reached from node 0, so no current can flow between them.
    #[error("graph is not connected: node {unreached_node} cannot be reached from node 0")]
    NotConnected {
        /// The lowest-indexed node outside node 0's component.
        unreached_node: usize,
    },
    /// The grounded Laplacian was not numerically positive definite. It is for every
    /// connected graph, so this means a loss of precision, not bad input.
    #[error("Cholesky factorisation broke down at pivot {pivot_idx} (value {pivot_value:e})")]
    FactorisationFailed {
        /// Row (in elimination order) whose pivot was not positive.
        pivot_idx: usize,
        /// Value of that pivot.
        pivot_value: f64,
    },
}

/// Edge current-flow betweenness of every edge of a connected undirected graph with unit
/// conductances, in input order, normalised as networkx's
/// `edge_current_flow_betweenness_centrality(G, normalized=True)`:
///
/// `cfb(e) = Σ_{s<t} |I_st(e)| / ((n−1)(n−2))`,
///
/// where `I_st(e)` is the current through `e` when a unit current enters at `s` and leaves at
/// `t`. (networkx documents this as "normalized by 2/[(n−1)(n−2)]" of its unnormalised value,
/// which is half the pair sum; both read as the formula above.)
///
/// Nodes are `0..n_nodes`; each edge `(u, v)` is undirected and its direction is irrelevant.
///
/// # Errors
///
/// Checked in this order: [`ConnectivityError::TooFewNodes`] for `n_nodes < 3`,
/// [`NodeOutOfRange`](ConnectivityError::NodeOutOfRange) and
/// [`SelfLoop`](ConnectivityError::SelfLoop) for the first bad edge,
/// [`ParallelEdge`](ConnectivityError::ParallelEdge) for a repeated pair,
/// [`NotConnected`](ConnectivityError::NotConnected), and
/// [`FactorisationFailed`](ConnectivityError::FactorisationFailed) if precision runs out.
///
/// # Complexity
///
/// With `n` nodes, `m` edges and envelope profile `P = Σ_i w_i` of the grounded Laplacian in
/// the chosen node order (`w_i` = distance of row `i`'s first non-zero from the diagonal):
/// `O(Σ_i w_i²)` for the factorisation, `O(n · P)` for the grounded inverse and
/// `O(m · n log n)` for the pair sums (one sort of `n` values per edge, in one reused
/// buffer); validation is `O(m log m)` and choosing the node order a few breadth-first
/// searches, `O(n + m)` each. In total `O(m log m + Σ_i w_i² + n · P + m · n log n)`: in the
/// worst case (`w ~ n`) `O(n³ + m · n log n)`, on a lattice of width `w`
/// `O(n w² + n² w + m · n log n)`, where the sorts dominate. Memory is `n²` `f64` for the
/// grounded inverse (73 MB at 3 025 nodes, 203 MB at 5 041) plus `O(P + m)`.
///
/// Measured with `cargo bench -p mace-benches --bench cfb` (release, one thread, on a
/// loaded 2-core machine): 0.18 s for 1 540 nodes / 4 551 edges and 0.85 s for the
/// 8-connected 55 × 55 grid (3 025 nodes / 11 772 edges). A dense nalgebra Cholesky and
/// inverse of the same 3 024 × 3 024 block took 19 s alone.
pub fn edge_current_flow_betweenness(
    n_nodes: usize,
    edges: &[(usize, usize)],
) -> Result<Vec<f64>, ConnectivityError> {
    let adjacency = Adjacency::validated(n_nodes, edges)?;
    let order = cheaper_order(&adjacency);
    cfb_in_order(&adjacency, edges, &order)
}

/// Mean of the largest `k = ceil(fraction · len)` values, with `k` clamped into `1..=len`.
///
/// `fraction = 0.05` is "the top 5 %". The product is rounded up, so any non-empty input
/// contributes at least one value; a product within `1e-9` of an integer counts as that
/// integer, so that `0.05 · 60` (which is `3.0000000000000004` in `f64`) selects 3 values,
/// not 4. A `fraction` of 0 or below (or NaN) therefore gives the maximum and 1 or above the
/// overall mean. Values are ordered with `f64::total_cmp` (a positive NaN counts as the
/// largest). An empty slice gives NaN: there is nothing to average.
///
/// # Complexity
///
/// `O(len log len)` time (one sort of a copy), `O(len)` memory.
pub fn top_fraction_mean(values: &[f64], fraction: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let len = values.len();
    let exact = fraction * len as f64;
    // Guard the ceiling against products that land a rounding error above an integer.
    let k_wanted = (exact - 1e-9).ceil();
    let k = if k_wanted.is_nan() || k_wanted < 1.0 {
        1
    } else if k_wanted >= len as f64 {
        len
    } else {
        k_wanted as usize
    };
    let mut sorted = values.to_vec();
    sorted.sort_unstable_by(|a, b| b.total_cmp(a));
    sorted[..k].iter().sum::<f64>() / k as f64
}

/// Encounter probability `|E_comm| / C(|V|, 2)`: the share of all unordered position pairs
/// that can communicate (paper Sec. V-D).
///
/// With fewer than two vertices there is no pair at all and the result is defined as 0.0
/// (no encounter is possible). The count of pairs is computed in `f64`, so huge maps do not
/// overflow.
pub fn encounter_probability(n_vertices: usize, n_comm_edges: usize) -> f64 {
    if n_vertices < 2 {
        return 0.0;
    }
    let n = n_vertices as f64;
    let n_pairs = n * (n - 1.0) / 2.0;
    n_comm_edges as f64 / n_pairs
}

/// Neighbour lists of a validated simple connected graph, each sorted by node index.
#[derive(Debug)]
struct Adjacency {
    /// `neighbours[offsets[v]..offsets[v + 1]]` are the neighbours of `v`.
    offsets: Vec<usize>,
    neighbours: Vec<usize>,
}

impl Adjacency {
    /// Checks the input in the order documented on [`edge_current_flow_betweenness`] and
    /// builds the neighbour lists.
    fn validated(n_nodes: usize, edges: &[(usize, usize)]) -> Result<Self, ConnectivityError> {
        if n_nodes < 3 {
            return Err(ConnectivityError::TooFewNodes { n_nodes });
        }
        for (edge_idx, &(u, v)) in edges.iter().enumerate() {
            if u >= n_nodes || v >= n_nodes {
                return Err(ConnectivityError::NodeOutOfRange { edge_idx, u, v, n_nodes });
            }
            if u == v {
                return Err(ConnectivityError::SelfLoop { edge_idx, node: u });
            }
        }

        // Sorting edge positions by their normalised endpoint pair puts duplicates next to
        // each other; the stable sort keeps the earlier position first for the error.
        let mut by_pair: Vec<usize> = (0..edges.len()).collect();
        let key = |edge_idx: usize| {
            let (u, v) = edges[edge_idx];
            (u.min(v), u.max(v))
        };
        by_pair.sort_by_key(|&edge_idx| key(edge_idx));
        for pair in by_pair.windows(2) {
            if key(pair[0]) == key(pair[1]) {
                let (u, v) = key(pair[0]);
                return Err(ConnectivityError::ParallelEdge {
                    first_edge_idx: pair[0],
                    second_edge_idx: pair[1],
                    u,
                    v,
                });
            }
        }

        let mut degree = vec![0usize; n_nodes];
        for &(u, v) in edges {
            degree[u] += 1;
            degree[v] += 1;
        }
        let mut offsets = Vec::with_capacity(n_nodes + 1);
        offsets.push(0);
        for d in &degree {
            offsets.push(offsets[offsets.len() - 1] + d);
        }
        let mut fill = offsets[..n_nodes].to_vec();
        let mut neighbours = vec![0usize; offsets[n_nodes]];
        for &(u, v) in edges {
            neighbours[fill[u]] = v;
            fill[u] += 1;
            neighbours[fill[v]] = u;
            fill[v] += 1;
        }
        for v in 0..n_nodes {
            neighbours[offsets[v]..offsets[v + 1]].sort_unstable();
        }
        let adjacency = Self { offsets, neighbours };

        let levels = adjacency.bfs_levels(0);
        if let Some(unreached_node) = levels.iter().position(|&level| level == UNSEEN) {
            return Err(ConnectivityError::NotConnected { unreached_node });
        }
        Ok(adjacency)
    }

    fn n_nodes(&self) -> usize {
        self.offsets.len() - 1
    }

    fn neighbours(&self, v: usize) -> &[usize] {
        &self.neighbours[self.offsets[v]..self.offsets[v + 1]]
    }

    fn degree(&self, v: usize) -> usize {
        self.offsets[v + 1] - self.offsets[v]
    }

    /// Breadth-first level of every node from `root`; [`UNSEEN`] where unreachable.
    fn bfs_levels(&self, root: usize) -> Vec<usize> {
        let mut levels = vec![UNSEEN; self.n_nodes()];
        let mut queue = VecDeque::new();
        levels[root] = 0;
        queue.push_back(root);
        while let Some(v) = queue.pop_front() {
            for &w in self.neighbours(v) {
                if levels[w] == UNSEEN {
                    levels[w] = levels[v] + 1;
                    queue.push_back(w);
                }
            }
        }
        levels
    }
}

const UNSEEN: usize = usize::MAX;

/// The node order (position → node) with the cheaper envelope: the input order or reverse
/// Cuthill–McKee. Row-major grid indices are already near-optimal for square lattices (an
/// 8-connected `w`-wide grid has envelope width `w + 1`, while Cuthill–McKee's breadth-first
/// levels are L-shaped rings up to twice as long); reverse Cuthill–McKee wins on wide strips
/// indexed the long way and on irregular graphs. Ties keep the input order.
fn cheaper_order(adjacency: &Adjacency) -> Vec<usize> {
    let identity: Vec<usize> = (0..adjacency.n_nodes()).collect();
    let rcm = reverse_cuthill_mckee(adjacency);
    if envelope_cost(adjacency, &rcm) < envelope_cost(adjacency, &identity) {
        rcm
    } else {
        identity
    }
}

/// Estimated flops of factorisation plus grounded inverse for `order`, the quantity in the
/// `# Complexity` note of [`edge_current_flow_betweenness`]. Exact integers, so comparisons
/// are deterministic.
fn envelope_cost(adjacency: &Adjacency, order: &[usize]) -> u128 {
    let n = order.len();
    let first = envelope_first_columns(adjacency, order, &inverse_permutation(order));
    let mut profile: u128 = 0;
    let mut factor: u128 = 0;
    for (row, &first_col) in first.iter().enumerate() {
        let width = (row - first_col) as u128;
        profile += width + 1;
        factor += width * width;
    }
    factor + 3 * n as u128 * profile
}

/// Reverse Cuthill–McKee order (position → node) of a connected graph, started from a
/// pseudo-peripheral node (George & Liu's level-structure search); neighbours are visited by
/// ascending degree, ties by index.
fn reverse_cuthill_mckee(adjacency: &Adjacency) -> Vec<usize> {
    let n = adjacency.n_nodes();
    let min_degree_node = |candidates: &mut dyn Iterator<Item = usize>| {
        candidates.min_by_key(|&v| (adjacency.degree(v), v)).unwrap_or(0)
    };

    let mut root = min_degree_node(&mut (0..n));
    let mut levels = adjacency.bfs_levels(root);
    let mut eccentricity = levels.iter().copied().max().unwrap_or(0);
    loop {
        let root_levels = &levels;
        let candidate = min_degree_node(&mut (0..n).filter(|&v| root_levels[v] == eccentricity));
        let candidate_levels = adjacency.bfs_levels(candidate);
        let candidate_eccentricity = candidate_levels.iter().copied().max().unwrap_or(0);
        if candidate_eccentricity <= eccentricity {
            break;
        }
        root = candidate;
        levels = candidate_levels;
        eccentricity = candidate_eccentricity;
    }

    let mut order = Vec::with_capacity(n);
    let mut seen = vec![false; n];
    let mut sorted_neighbours = Vec::new();
    seen[root] = true;
    order.push(root);
    let mut head = 0;
    while head < order.len() {
        let v = order[head];
        head += 1;
        sorted_neighbours.clear();
        sorted_neighbours.extend(adjacency.neighbours(v).iter().copied().filter(|&w| !seen[w]));
        sorted_neighbours.sort_unstable_by_key(|&w| (adjacency.degree(w), w));
        for &w in &sorted_neighbours {
            seen[w] = true;
            order.push(w);
        }
    }
    order.reverse();
    order
}

fn inverse_permutation(order: &[usize]) -> Vec<usize> {
    let mut position = vec![0; order.len()];
    for (pos, &node) in order.iter().enumerate() {
        position[node] = pos;
    }
    position
}

/// For each row of the grounded Laplacian in `order` (the last position is grounded and left
/// out), the column of its first non-zero entry.
fn envelope_first_columns(
    adjacency: &Adjacency,
    order: &[usize],
    position: &[usize],
) -> Vec<usize> {
    let n_grounded = order.len() - 1;
    (0..n_grounded)
        .map(|row| {
            adjacency
                .neighbours(order[row])
                .iter()
                .map(|&w| position[w])
                .filter(|&col| col < n_grounded)
                .fold(row, usize::min)
        })
        .collect()
}

/// The current-flow betweenness with nodes eliminated in `order` (position → node); the
/// node at the last position is grounded. Any order gives the same values up to rounding.
fn cfb_in_order(
    adjacency: &Adjacency,
    edges: &[(usize, usize)],
    order: &[usize],
) -> Result<Vec<f64>, ConnectivityError> {
    let n = adjacency.n_nodes();
    let position = inverse_permutation(order);
    let factor = EnvelopeCholesky::factor(adjacency, order, &position)?;
    let inverse = factor.grounded_inverse();

    let normalisation = ((n - 1) * (n - 2)) as f64;
    // One buffer for every edge's potential differences, held as sort keys.
    let mut potential_diff_keys = vec![0u64; n];
    let values = edges
        .iter()
        .map(|&(u, v)| {
            let col_u = inverse.column(position[u]);
            let col_v = inverse.column(position[v]);
            for ((key, &cu), &cv) in potential_diff_keys.iter_mut().zip(col_u).zip(col_v) {
                *key = total_order_key(cu - cv);
            }
            sum_abs_pair_differences(&mut potential_diff_keys) / normalisation
        })
        .collect();
    Ok(values)
}

/// `Σ_{s<t} |x_s − x_t|` over the values whose [`total_order_key`]s are given, by sorting the
/// keys in place: with `x` ascending, element `i` is the larger of `i` pairs and the smaller
/// of `n − 1 − i`, so the sum is `Σ_i x_i (2i − n + 1)`.
///
/// Sorting integer keys gives the order of `f64::total_cmp` with cheaper comparisons, which
/// matters because these sorts are most of the run time on lattices.
fn sum_abs_pair_differences(keys: &mut [u64]) -> f64 {
    keys.sort_unstable();
    let n = keys.len() as f64;
    keys.iter()
        .enumerate()
        .map(|(i, &key)| value_of_order_key(key) * (2.0 * i as f64 - n + 1.0))
        .sum()
}

/// A `u64` whose unsigned order is `f64::total_cmp`'s order: negative values have all bits
/// flipped (so larger magnitudes sort lower), non-negative ones only the sign bit (so they
/// sort above every negative).
fn total_order_key(x: f64) -> u64 {
    let bits = x.to_bits();
    let negative_mask = ((bits as i64) >> 63) as u64;
    bits ^ (negative_mask | (1 << 63))
}

/// Inverse of [`total_order_key`].
fn value_of_order_key(key: u64) -> f64 {
    let bits = if key >> 63 == 1 { key ^ (1 << 63) } else { !key };
    f64::from_bits(bits)
}

/// Lower Cholesky factor `L` of the grounded Laplacian, stored by rows within the envelope:
/// row `i` holds columns `first[i]..=i`, contiguously, diagonal last. Fill-in stays inside
/// the envelope, so no other entries are ever needed.
#[derive(Debug)]
struct EnvelopeCholesky {
    first: Vec<usize>,
    /// Row `i` occupies `values[row_start[i]..row_start[i + 1]]`.
    row_start: Vec<usize>,
    values: Vec<f64>,
}

impl EnvelopeCholesky {
    /// Assembles the Laplacian with the node at `order`'s last position removed and factors
    /// it in place, row by row (each entry is a dot product of two contiguous row slices).
    fn factor(
        adjacency: &Adjacency,
        order: &[usize],
        position: &[usize],
    ) -> Result<Self, ConnectivityError> {
        let first = envelope_first_columns(adjacency, order, position);
        let n_grounded = first.len();
        let mut row_start = Vec::with_capacity(n_grounded + 1);
        row_start.push(0);
        for (row, &first_col) in first.iter().enumerate() {
            row_start.push(row_start[row] + row - first_col + 1);
        }
        let mut values = vec![0.0; row_start[n_grounded]];
        for row in 0..n_grounded {
            let node = order[row];
            // The grounded node's edges still count in the degree: grounding removes its row
            // and column, not its conductances.
            values[row_start[row + 1] - 1] = adjacency.degree(node) as f64;
            for &w in adjacency.neighbours(node) {
                let col = position[w];
                if col < row {
                    values[row_start[row] + col - first[row]] = -1.0;
                }
            }
        }

        for row in 0..n_grounded {
            let (done, current) = values.split_at_mut(row_start[row]);
            let current = &mut current[..row_start[row + 1] - row_start[row]];
            let first_row = first[row];
            for col in first_row..row {
                let first_col = first[col];
                let k0 = first_row.max(first_col);
                let col_row = &done[row_start[col]..row_start[col + 1]];
                let from_row = &current[k0 - first_row..col - first_row];
                let from_col = &col_row[k0 - first_col..col - first_col];
                let diag_col = col_row[col - first_col];
                let correction = dot(from_row, from_col);
                let entry = &mut current[col - first_row];
                *entry = (*entry - correction) / diag_col;
            }
            let (off_diag, diag) = current.split_at_mut(row - first_row);
            let pivot = diag[0] - dot(off_diag, off_diag);
            if !(pivot > 0.0 && pivot.is_finite()) {
                return Err(ConnectivityError::FactorisationFailed {
                    pivot_idx: row,
                    pivot_value: pivot,
                });
            }
            diag[0] = pivot.sqrt();
        }
        Ok(Self { first, row_start, values })
    }

    fn row(&self, row: usize) -> &[f64] {
        &self.values[self.row_start[row]..self.row_start[row + 1]]
    }

    /// `C = (L Lᵀ)⁻¹` padded with a zero row and column for the grounded node, as `n`
    /// columns of length `n` (positions in elimination order).
    fn grounded_inverse(&self) -> DenseSymmetric {
        let n_grounded = self.first.len();
        let n = n_grounded + 1;
        let mut data = vec![0.0; n * n];
        for (col, column) in data.chunks_exact_mut(n).take(n_grounded).enumerate() {
            self.solve_unit(col, &mut column[..n_grounded]);
        }
        DenseSymmetric { n, data }
    }

    /// Overwrites `x` with `(L Lᵀ)⁻¹ e_col`.
    fn solve_unit(&self, col: usize, x: &mut [f64]) {
        let n_grounded = x.len();
        // Forward substitution L y = e_col: y is zero above `col`.
        x[..col].fill(0.0);
        x[col] = 1.0 / self.row(col)[col - self.first[col]];
        for row in col + 1..n_grounded {
            let first_row = self.first[row];
            let values = self.row(row);
            let diag = values[row - first_row];
            let lo = first_row.max(col);
            x[row] = if lo < row {
                -dot(&values[lo - first_row..row - first_row], &x[lo..row]) / diag
            } else {
                0.0
            };
        }
        // Back substitution Lᵀ x = y, column-oriented on Lᵀ: row `row` of L is column
        // `row` of Lᵀ, so once x[row] is final it is subtracted from the rows above.
        for row in (0..n_grounded).rev() {
            let first_row = self.first[row];
            let values = self.row(row);
            let x_row = x[row] / values[row - first_row];
            x[row] = x_row;
            for (xk, &l) in x[first_row..row].iter_mut().zip(&values[..row - first_row]) {
                *xk -= l * x_row;
            }
        }
    }
}

/// A dense symmetric `n × n` matrix stored by columns.
#[derive(Debug)]
struct DenseSymmetric {
    n: usize,
    data: Vec<f64>,
}

impl DenseSymmetric {
    fn column(&self, col: usize) -> &[f64] {
        &self.data[col * self.n..(col + 1) * self.n]
    }
}

/// Dot product with four independent accumulators, so the additions pipeline (and the
/// compiler may vectorise) instead of waiting on one serial chain.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let chunks_a = a.chunks_exact(4);
    let chunks_b = b.chunks_exact(4);
    let tail: f64 = chunks_a.remainder().iter().zip(chunks_b.remainder()).map(|(x, y)| x * y).sum();
    for (ca, cb) in chunks_a.zip(chunks_b) {
        for lane in 0..4 {
            acc[lane] += ca[lane] * cb[lane];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const TOL: f64 = 1e-9;

    fn path(n: usize) -> Vec<(usize, usize)> {
        (0..n - 1).map(|i| (i, i + 1)).collect()
    }

    fn cycle(n: usize) -> Vec<(usize, usize)> {
        (0..n).map(|i| (i, (i + 1) % n)).collect()
    }

    fn complete(n: usize) -> Vec<(usize, usize)> {
        (0..n).flat_map(|u| (u + 1..n).map(move |v| (u, v))).collect()
    }

    /// Row-major `rows × cols` grid; 4- or 8-connected.
    fn grid(rows: usize, cols: usize, diagonals: bool) -> Vec<(usize, usize)> {
        let idx = |r: usize, c: usize| r * cols + c;
        let mut edges = Vec::new();
        for r in 0..rows {
            for c in 0..cols {
                if c + 1 < cols {
                    edges.push((idx(r, c), idx(r, c + 1)));
                }
                if r + 1 < rows {
                    edges.push((idx(r, c), idx(r + 1, c)));
                    if diagonals && c + 1 < cols {
                        edges.push((idx(r, c), idx(r + 1, c + 1)));
                    }
                    if diagonals && c > 0 {
                        edges.push((idx(r, c), idx(r + 1, c - 1)));
                    }
                }
            }
        }
        edges
    }

    /// A random spanning tree (each node joins a random earlier one, labels shuffled) plus up
    /// to `extra` random chords, without duplicates.
    fn random_connected(n: usize, extra: usize, seed: u64) -> Vec<(usize, usize)> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut label: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            label.swap(i, rng.random_range(0..=i));
        }
        let mut edges: Vec<(usize, usize)> =
            (1..n).map(|i| (label[i], label[rng.random_range(0..i)])).collect();
        for _ in 0..extra {
            let u = rng.random_range(0..n);
            let v = rng.random_range(0..n);
            if u != v && !edges.iter().any(|&(a, b)| (a, b) == (u, v) || (a, b) == (v, u)) {
                edges.push((u, v));
            }
        }
        edges
    }

    /// Independent reference: the Moore–Penrose pseudo-inverse of the full Laplacian of a
    /// connected graph, `L⁺ = (L + J/n)⁻¹ − J/n` (`J` all ones; a direct inverse rather than
    /// an SVD, which proved inaccurate on a random 7-node graph), and for every edge the
    /// absolute current summed over all pairs `s < t` directly.
    fn naive_cfb(n: usize, edges: &[(usize, usize)]) -> Vec<f64> {
        let mut laplacian = DMatrix::<f64>::zeros(n, n);
        for &(u, v) in edges {
            laplacian[(u, u)] += 1.0;
            laplacian[(v, v)] += 1.0;
            laplacian[(u, v)] -= 1.0;
            laplacian[(v, u)] -= 1.0;
        }
        let j = DMatrix::<f64>::from_element(n, n, 1.0 / n as f64);
        let pinv =
            (&laplacian + &j).try_inverse().expect("L + J/n is invertible for a connected graph")
                - j;
        let norm = ((n - 1) * (n - 2)) as f64;
        edges
            .iter()
            .map(|&(u, v)| {
                let mut total = 0.0;
                for s in 0..n {
                    for t in s + 1..n {
                        let potential_u = pinv[(u, s)] - pinv[(u, t)];
                        let potential_v = pinv[(v, s)] - pinv[(v, t)];
                        total += (potential_u - potential_v).abs();
                    }
                }
                total / norm
            })
            .collect()
    }

    fn assert_close(actual: &[f64], expected: &[f64], what: &str) {
        assert_eq!(actual.len(), expected.len(), "{what}: length");
        for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
            assert!((a - e).abs() <= TOL, "{what}: edge {i}: got {a}, expected {e}");
        }
    }

    fn check_against_naive(n: usize, edges: &[(usize, usize)], what: &str) {
        let got = edge_current_flow_betweenness(n, edges).expect(what);
        assert_close(&got, &naive_cfb(n, edges), what);
    }

    #[test]
    fn matches_pseudo_inverse_reference_on_small_graphs() {
        check_against_naive(3, &path(3), "path 3");
        check_against_naive(12, &path(12), "path 12");
        check_against_naive(3, &cycle(3), "cycle 3");
        check_against_naive(11, &cycle(11), "cycle 11");
        check_against_naive(7, &complete(7), "complete 7");
        check_against_naive(20, &grid(4, 5, false), "grid 4x5 4-connected");
        check_against_naive(24, &grid(4, 6, true), "grid 4x6 8-connected");
        check_against_naive(30, &grid(2, 15, true), "grid 2x15 8-connected");
        check_against_naive(25, &random_connected(25, 30, 7), "random 25");
        check_against_naive(18, &random_connected(18, 0, 3), "random tree 18");
    }

    #[test]
    fn every_node_order_gives_the_same_values() {
        // The public function picks row-major or RCM; here both, and a random order, are
        // forced, so each elimination path and every choice of grounded node is exercised.
        let n = 24;
        let edges = grid(4, 6, true);
        let adjacency = Adjacency::validated(n, &edges).unwrap();
        let expected = naive_cfb(n, &edges);
        let identity: Vec<usize> = (0..n).collect();
        let mut shuffled = identity.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for i in (1..n).rev() {
            shuffled.swap(i, rng.random_range(0..=i));
        }
        for order in [identity, reverse_cuthill_mckee(&adjacency), shuffled] {
            let got = cfb_in_order(&adjacency, &edges, &order).unwrap();
            assert_close(&got, &expected, &format!("order {order:?}"));
        }
    }

    #[test]
    fn path_edge_counts_the_pairs_it_separates() {
        // On a path every s–t current runs along the unique route, so edge (k, k+1) carries
        // exactly 1 for each pair with one end in 0..=k and the other in k+1..n:
        // (k + 1)(n − k − 1) pairs, before dividing by (n − 1)(n − 2).
        let n = 9;
        let got = edge_current_flow_betweenness(n, &path(n)).unwrap();
        for (k, value) in got.iter().enumerate() {
            let pairs = ((k + 1) * (n - k - 1)) as f64;
            let expected = pairs / ((n - 1) * (n - 2)) as f64;
            assert!((value - expected).abs() <= TOL, "edge {k}: {value} vs {expected}");
        }
    }

    #[test]
    fn tree_bridges_count_separated_pairs() {
        // Every edge of a tree is a bridge: it carries the full unit current for exactly the
        // pairs it separates, a · b for component sizes a and b (a star splits 1 | n−1).
        let n = 15;
        let star: Vec<(usize, usize)> = (1..n).map(|leaf| (0, leaf)).collect();
        let tree = random_connected(n, 0, 21);
        for edges in [star, tree] {
            let got = edge_current_flow_betweenness(n, &edges).unwrap();
            for (edge_idx, value) in got.iter().enumerate() {
                // Size of the side of `edges[edge_idx].0` once the edge is cut.
                let mut side = vec![edges[edge_idx].0];
                let mut seen = vec![false; n];
                seen[edges[edge_idx].0] = true;
                while let Some(v) = side.pop() {
                    for (other_idx, &(a, b)) in edges.iter().enumerate() {
                        let w = if a == v {
                            b
                        } else if b == v {
                            a
                        } else {
                            continue;
                        };
                        if other_idx != edge_idx && !seen[w] {
                            seen[w] = true;
                            side.push(w);
                        }
                    }
                }
                let a = seen.iter().filter(|&&s| s).count();
                let expected = (a * (n - a)) as f64 / ((n - 1) * (n - 2)) as f64;
                assert!((value - expected).abs() <= TOL, "edge {edge_idx}: {value} vs {expected}");
            }
        }
    }

    #[test]
    fn matches_values_printed_by_networkx() {
        // Two triangles-and-a-square joined by two edges, plus a pendant node. The expected
        // values were printed by networkx 3.6.1's
        // `edge_current_flow_betweenness_centrality(G, normalized=True)` for this edge list
        // (nodes 0..8), so this pins the normalisation to networkx's, not only to our reading
        // of it.
        let edges =
            [(0, 1), (1, 2), (2, 3), (3, 0), (2, 4), (4, 5), (5, 6), (6, 4), (6, 7), (1, 5)];
        let networkx = [
            0.17595818815331007,
            0.13124274099883854,
            0.17595818815331002,
            0.14866434378629495,
            0.22183507549361206,
            0.11033681765389082,
            0.18060394889663187,
            0.18060394889663184,
            0.16666666666666666,
            0.22183507549361212,
        ];
        let got = edge_current_flow_betweenness(8, &edges).unwrap();
        assert_close(&got, &networkx, "networkx reference");
    }

    #[test]
    fn cycle_edges_are_equal_and_match_the_closed_form() {
        // For s, t whose shorter arc has d edges, the current splits inversely to arc
        // length: (n−d)/n on each of the d short-arc edges and d/n on each of the n−d long-arc
        // edges, 2d(n−d)/n over all edges. By rotation symmetry each edge gets 1/n of the
        // total over pairs. Σ_{s<t} d(n−d) = (n/2) Σ_{k=1}^{n−1} k(n−k) = n²(n²−1)/12, so each
        // edge's pair sum is (2/n²) · n²(n²−1)/12 = (n²−1)/6 (e.g. 4/3 on a triangle: 2/3 from
        // its own pair, 1/3 from each of the other two).
        for n in [3usize, 4, 7, 10] {
            let got = edge_current_flow_betweenness(n, &cycle(n)).unwrap();
            let expected = ((n * n - 1) as f64 / 6.0) / ((n - 1) * (n - 2)) as f64;
            for value in got {
                assert!((value - expected).abs() <= TOL, "cycle {n}: {value} vs {expected}");
            }
        }
    }

    #[test]
    fn complete_graph_matches_the_closed_form() {
        // In K_n a unit s–t current sends 2/n along edge st and 1/n along each two-edge route
        // s–x–t (by symmetry every x ≠ s, t sits at the mid potential). Edge ab carries 2/n
        // for the pair {a, b}, 1/n for each of the 2(n−2) pairs with exactly one end in
        // {a, b}, and 0 for the rest (a and b are at equal potential): 2(n−1)/n in total.
        for n in [3usize, 5, 9] {
            let got = edge_current_flow_betweenness(n, &complete(n)).unwrap();
            let expected = (2.0 * (n - 1) as f64 / n as f64) / ((n - 1) * (n - 2)) as f64;
            for value in got {
                assert!((value - expected).abs() <= TOL, "K_{n}: {value} vs {expected}");
            }
        }
    }

    #[test]
    fn values_follow_input_order_and_ignore_edge_direction() {
        let n = 20;
        let edges = grid(4, 5, false);
        let forward = edge_current_flow_betweenness(n, &edges).unwrap();
        let reversed: Vec<(usize, usize)> = edges.iter().rev().map(|&(u, v)| (v, u)).collect();
        let backward = edge_current_flow_betweenness(n, &reversed).unwrap();
        let mut backward_in_forward_order = backward.clone();
        backward_in_forward_order.reverse();
        assert_close(&backward_in_forward_order, &forward, "reversed list");
        // A bridge carries more than an edge on a cycle: the grid's middle edges beat its
        // corners, so the order really is per edge and not a constant.
        assert!(forward.iter().any(|&v| (v - forward[0]).abs() > 1e-3));
    }

    #[test]
    fn errors_name_the_offending_input() {
        use ConnectivityError as E;
        assert_eq!(edge_current_flow_betweenness(2, &[(0, 1)]), Err(E::TooFewNodes { n_nodes: 2 }));
        assert_eq!(edge_current_flow_betweenness(0, &[]), Err(E::TooFewNodes { n_nodes: 0 }));
        assert_eq!(
            edge_current_flow_betweenness(3, &[(0, 1), (1, 3)]),
            Err(E::NodeOutOfRange { edge_idx: 1, u: 1, v: 3, n_nodes: 3 })
        );
        assert_eq!(
            edge_current_flow_betweenness(3, &[(0, 1), (2, 2), (1, 2)]),
            Err(E::SelfLoop { edge_idx: 1, node: 2 })
        );
        assert_eq!(
            edge_current_flow_betweenness(4, &[(2, 1), (0, 1), (1, 3), (1, 2)]),
            Err(E::ParallelEdge { first_edge_idx: 0, second_edge_idx: 3, u: 1, v: 2 })
        );
        assert_eq!(
            edge_current_flow_betweenness(5, &[(0, 1), (1, 2), (3, 4)]),
            Err(E::NotConnected { unreached_node: 3 })
        );
        assert_eq!(
            edge_current_flow_betweenness(3, &[]),
            Err(E::NotConnected { unreached_node: 1 })
        );
    }

    #[test]
    fn pair_sum_by_sorting_matches_the_double_loop() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let x: Vec<f64> = (0..57).map(|_| rng.random_range(-2.0..2.0)).collect();
        let mut direct = 0.0;
        for s in 0..x.len() {
            for t in s + 1..x.len() {
                direct += (x[s] - x[t]).abs();
            }
        }
        let mut keys: Vec<u64> = x.iter().map(|&v| total_order_key(v)).collect();
        assert!((sum_abs_pair_differences(&mut keys) - direct).abs() <= 1e-9);
    }

    #[test]
    fn order_keys_sort_like_total_cmp_and_round_trip() {
        let values = [
            f64::NEG_INFINITY,
            -1.5,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            1e-300,
            0.25,
            3.0,
            f64::INFINITY,
        ];
        for pair in values.windows(2) {
            assert_eq!(pair[0].total_cmp(&pair[1]), std::cmp::Ordering::Less);
            assert!(total_order_key(pair[0]) < total_order_key(pair[1]), "{pair:?}");
        }
        for v in values {
            assert_eq!(value_of_order_key(total_order_key(v)).to_bits(), v.to_bits());
        }
    }

    #[test]
    fn rcm_picks_the_narrow_direction_of_a_strip() {
        // A 2 × 40 strip indexed row-major has envelope width 41; RCM walks it along its
        // length with width about 2, and the cost estimate must prefer it.
        let n = 80;
        let adjacency = Adjacency::validated(n, &grid(2, 40, true)).unwrap();
        let identity: Vec<usize> = (0..n).collect();
        let rcm = reverse_cuthill_mckee(&adjacency);
        assert!(envelope_cost(&adjacency, &rcm) < envelope_cost(&adjacency, &identity));
        assert_eq!(cheaper_order(&adjacency), rcm);
        let mut sorted = rcm.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, identity, "RCM is a permutation");
    }

    #[test]
    fn top_fraction_mean_rounds_the_count_up() {
        let hundred: Vec<f64> = (1..=100).rev().map(f64::from).collect();
        // Top 5 of 100 are 96..=100.
        assert_eq!(top_fraction_mean(&hundred, 0.05), 98.0);
        // 0.05 · 60 is 3.0000000000000004 in f64; it must still select 3 values (58, 59, 60).
        let sixty: Vec<f64> = (1..=60).map(f64::from).collect();
        assert_eq!(top_fraction_mean(&sixty, 0.05), 59.0);
        // 0.05 · 30 = 1.5 rounds up to 2: (29 + 30) / 2.
        let thirty: Vec<f64> = (1..=30).map(f64::from).collect();
        assert_eq!(top_fraction_mean(&thirty, 0.05), 29.5);
        // Tiny inputs still give one value; fractions outside (0, 1] clamp.
        assert_eq!(top_fraction_mean(&[3.0, 7.0, 5.0], 0.05), 7.0);
        assert_eq!(top_fraction_mean(&[3.0, 7.0, 5.0], 0.0), 7.0);
        assert_eq!(top_fraction_mean(&[3.0, 7.0, 5.0], 2.0), 5.0);
        assert!(top_fraction_mean(&[], 0.05).is_nan());
    }

    #[test]
    fn encounter_probability_is_the_share_of_pairs() {
        assert_eq!(encounter_probability(4, 6), 1.0);
        assert_eq!(encounter_probability(10, 9), 0.2);
        assert_eq!(encounter_probability(1, 0), 0.0);
        assert_eq!(encounter_probability(0, 0), 0.0);
    }

    /// Regression: nalgebra's SVD pseudo-inverse was off by 4e-4 on this graph (the values
    /// here were confirmed with exact rational arithmetic: edge 0 is exactly 61/645).
    #[test]
    fn reference_is_exact_on_the_graph_that_broke_the_svd() {
        let edges = random_connected(7, 18, 7447096005118683074);
        let got = edge_current_flow_betweenness(7, &edges).unwrap();
        assert!((got[0] - 61.0 / 645.0).abs() < 1e-12, "{}", got[0]);
        assert_close(&got, &naive_cfb(7, &edges), "regression graph");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        #[test]
        fn random_graphs_match_the_reference(n in 3usize..16, extra in 0usize..25, seed: u64) {
            let edges = random_connected(n, extra, seed);
            let got = edge_current_flow_betweenness(n, &edges).unwrap();
            let expected = naive_cfb(n, &edges);
            for (a, e) in got.iter().zip(&expected) {
                prop_assert!((a - e).abs() <= TOL, "{a} vs {e}");
            }
        }
    }
}
