//! The budgeted vehicle-orienteering problem (VOP) a MACE robot solves at a communication
//! window (paper Sec. IV-C, SPEC §6): start at the robot, collect frontier prizes, end at any
//! point of the corridor `C_ij`, travel at most `B = t_c − t`.
//!
//! This module holds the problem type ([`VopInstance`], validated once at construction), the
//! answer ([`Solution`]) and the slack fallback ([`plan_detour`]). The phases live in
//! sub-modules:
//!
//! - [`heuristic`]: insertion by best prize per added length, 2-opt and exchange, then
//!   drop-and-refill, tried per sink, with a reusable [`VopWorkspace`]. This is what the
//!   simulation calls.
//! - [`exact`]: dynamic programming over subsets of prize nodes, for small instances (tests,
//!   verification by users).
//! - [`instance`]: the JSON instance format read by `mace vop solve`.
//! - [`random`]: a seeded family of random detour-shaped instances, scored by the quality
//!   test and timed by the bench.
//!
//! It deliberately knows nothing about grids or robots: the caller builds the distance matrix
//! (the simulation from Dijkstra passes on `G_move`) and maps node indices back to places.
//!
//! # The problem
//!
//! `n` nodes with a symmetric distance matrix (`f64::INFINITY` = unreachable), one `source`,
//! one or more `sinks`, a prize per node (`0` on the source and the sinks) and a `budget`. A
//! **route** is `source → distinct prize nodes → exactly one sink`; its length (sum of the
//! matrix entries along it) must be finite and at most the budget. Only nodes with a positive
//! prize are ever visited; a route never passes through another sink or a zero-prize node.
//! Routes are ranked by total prize (higher first), then length (shorter first), then the
//! node sequence (lexicographically smaller first), so every solver here is deterministic.
//! Distances and budget share one unit, whatever the caller uses (the simulation: steps).

pub mod exact;
pub mod heuristic;
pub mod instance;
pub mod random;

pub use exact::{EXACT_MAX_PRIZE_NODES, solve_exact};
pub use heuristic::{SolveOptions, VopWorkspace, solve};
pub use instance::{InstanceFile, parse_instance};

use serde::Serialize;
use std::cmp::Ordering;

/// Why a VOP instance (or an exact solve) was refused. Every variant names the field at
/// fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VopError {
    /// The instance has no nodes at all.
    #[error("distances is empty: an instance needs at least a source and a sink")]
    Empty,
    /// A row of the distance matrix has the wrong length.
    #[error("distances row {row} has {got} entries, expected {expected}")]
    NotSquare {
        /// 0-based row index.
        row: usize,
        /// Entries found on that row.
        got: usize,
        /// Number of rows (= nodes).
        expected: usize,
    },
    /// A flat (row-major) distance matrix whose length is not `n²`.
    #[error("distances has {got} entries, expected {expected} ({n} x {n})")]
    FlatLength {
        /// Entries given.
        got: usize,
        /// `n * n`.
        expected: usize,
        /// Number of nodes.
        n: usize,
    },
    /// A distance is negative or NaN.
    #[error("distances[{row}][{col}] is {value}; distances must be ≥ 0 (or inf), not NaN")]
    BadDistance {
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// `d[i][j]` and `d[j][i]` differ by more than rounding.
    #[error("distances is not symmetric: [{row}][{col}] = {a} but [{col}][{row}] = {b}")]
    Asymmetric {
        /// 0-based row of the first entry.
        row: usize,
        /// 0-based column of the first entry.
        col: usize,
        /// `d[row][col]`.
        a: f64,
        /// `d[col][row]`.
        b: f64,
    },
    /// A coordinate is not finite.
    #[error("coordinates[{index}] is [{x}, {y}]; coordinates must be finite")]
    BadCoordinate {
        /// 0-based point index.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// `prizes` does not have one entry per node.
    #[error("prizes has {got} entries, expected {expected}")]
    PrizesLength {
        /// Entries given.
        got: usize,
        /// Number of nodes.
        expected: usize,
    },
    /// A prize is negative, infinite or NaN.
    #[error("prizes[{node}] is {value}; prizes must be finite and ≥ 0")]
    BadPrize {
        /// 0-based node.
        node: usize,
        /// The offending value.
        value: f64,
    },
    /// The source or a sink carries a non-zero prize.
    #[error("prizes[{node}] is {value} but node {node} is {role}, which carries no prize")]
    PrizeOnEndpoint {
        /// 0-based node.
        node: usize,
        /// The prize given.
        value: f64,
        /// `"the source"` or `"a sink"`.
        role: &'static str,
    },
    /// `source` is not a node index.
    #[error("source {node} out of range ({n} nodes)")]
    SourceOutOfRange {
        /// The index given.
        node: usize,
        /// Number of nodes.
        n: usize,
    },
    /// `sinks` is empty.
    #[error("sinks is empty: at least one sink is needed")]
    NoSinks,
    /// A sink is not a node index.
    #[error("sink {sink} out of range ({n} nodes)")]
    SinkOutOfRange {
        /// The index given.
        sink: usize,
        /// Number of nodes.
        n: usize,
    },
    /// A sink appears twice in `sinks`.
    #[error("sink {sink} listed twice in sinks")]
    DuplicateSink {
        /// The repeated index.
        sink: usize,
    },
    /// The source is also a sink. Add a second node at distance 0 from the source instead.
    #[error("source {node} is also listed in sinks; add a separate node at distance 0")]
    SourceIsSink {
        /// The index.
        node: usize,
    },
    /// The budget is NaN.
    #[error("budget is NaN")]
    BadBudget,
    /// The slack of the fallback is negative or NaN.
    #[error("slack is {0}; slack must be ≥ 0")]
    BadSlack(f64),
    /// `max_sinks` is zero.
    #[error("max_sinks is 0; at least one sink must be tried")]
    ZeroMaxSinks,
    /// Too many prize nodes for [`solve_exact`].
    #[error("{count} prize nodes; the exact solver handles at most {max}")]
    TooManyPrizeNodes {
        /// Nodes with a positive prize.
        count: usize,
        /// [`EXACT_MAX_PRIZE_NODES`].
        max: usize,
    },
    /// The JSON text is malformed, has an unknown or missing field, or a value of the wrong
    /// type (serde_json's message, with line and column).
    #[error("bad JSON: {0}")]
    Json(String),
    /// Both or neither of `distances` and `coordinates` were given.
    #[error("give exactly one of `distances` and `coordinates`, found {0}")]
    Geometry(&'static str),
}

/// A validated VOP instance. Construct with [`VopInstance::new`] (row-major matrix) or
/// [`VopInstance::from_coordinates`] (Euclidean points); every solver on it is infallible.
#[derive(Debug, Clone, PartialEq)]
pub struct VopInstance {
    n: usize,
    /// Row-major `n × n`, made exactly symmetric (the larger of `d[i][j]`, `d[j][i]`, so a
    /// route within budget here is within budget in either direction of the input).
    dist: Vec<f64>,
    source: usize,
    sinks: Vec<usize>,
    prizes: Vec<f64>,
    budget: f64,
    /// Nodes with a positive prize, ascending: the only nodes a route may visit between
    /// source and sink.
    prize_nodes: Vec<usize>,
    /// `sinks` ordered by direct distance from the source, ties by index.
    sinks_by_distance: Vec<usize>,
}

/// Relative tolerance for the symmetry check: shortest-path searches run from either end
/// may sum the same edges in a different order and differ in the last bits.
const SYMMETRY_RTOL: f64 = 1e-9;

impl VopInstance {
    /// Validates and builds an instance from a row-major `n × n` distance matrix (`n =
    /// prizes.len()`); the diagonal is ignored. Pass the `Vec` back through
    /// [`VopInstance::into_distances`] to reuse its allocation.
    ///
    /// # Errors
    /// A [`VopError`] naming the field at fault: matrix length, a negative or NaN distance,
    /// asymmetry beyond rounding, prize count or value, a prize on the source or a sink,
    /// source or sink out of range, no sinks, a repeated sink, the source listed as a sink,
    /// a NaN budget.
    pub fn new(
        distances: Vec<f64>,
        source: usize,
        sinks: Vec<usize>,
        prizes: Vec<f64>,
        budget: f64,
    ) -> Result<Self, VopError> {
        let n = prizes.len();
        if distances.len() != n * n {
            // Name the more useful count: if the matrix is a perfect square, the prize list
            // is the odd one out.
            let root = (distances.len() as f64).sqrt().round() as usize;
            if root * root == distances.len() && root > 0 {
                return Err(VopError::PrizesLength { got: n, expected: root });
            }
            return Err(VopError::FlatLength { got: distances.len(), expected: n * n, n });
        }
        Self::validated(n, distances, source, sinks, prizes, budget)
    }

    /// Builds an instance from rows of a distance matrix (the JSON shape).
    ///
    /// # Errors
    /// As [`VopInstance::new`], plus [`VopError::NotSquare`] for a short or long row.
    pub fn from_rows(
        rows: &[Vec<f64>],
        source: usize,
        sinks: Vec<usize>,
        prizes: Vec<f64>,
        budget: f64,
    ) -> Result<Self, VopError> {
        let n = rows.len();
        let mut flat = Vec::with_capacity(n * n);
        for (row, r) in rows.iter().enumerate() {
            if r.len() != n {
                return Err(VopError::NotSquare { row, got: r.len(), expected: n });
            }
            flat.extend_from_slice(r);
        }
        if prizes.len() != n {
            return Err(VopError::PrizesLength { got: prizes.len(), expected: n });
        }
        Self::validated(n, flat, source, sinks, prizes, budget)
    }

    /// Builds an instance on points in the plane with Euclidean distances (every pair
    /// reachable).
    ///
    /// # Errors
    /// As [`VopInstance::new`], plus [`VopError::BadCoordinate`] for a non-finite point.
    pub fn from_coordinates(
        points: &[[f64; 2]],
        source: usize,
        sinks: Vec<usize>,
        prizes: Vec<f64>,
        budget: f64,
    ) -> Result<Self, VopError> {
        let n = points.len();
        if let Some((index, p)) =
            points.iter().enumerate().find(|(_, p)| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(VopError::BadCoordinate { index, x: p[0], y: p[1] });
        }
        if prizes.len() != n {
            return Err(VopError::PrizesLength { got: prizes.len(), expected: n });
        }
        let mut flat = vec![0.0; n * n];
        for i in 0..n {
            for j in (i + 1)..n {
                let d = (points[i][0] - points[j][0]).hypot(points[i][1] - points[j][1]);
                flat[i * n + j] = d;
                flat[j * n + i] = d;
            }
        }
        Self::validated(n, flat, source, sinks, prizes, budget)
    }

    fn validated(
        n: usize,
        mut dist: Vec<f64>,
        source: usize,
        sinks: Vec<usize>,
        prizes: Vec<f64>,
        budget: f64,
    ) -> Result<Self, VopError> {
        if n == 0 {
            return Err(VopError::Empty);
        }
        for row in 0..n {
            for col in 0..n {
                let value = dist[row * n + col];
                if row != col && (value.is_nan() || value < 0.0) {
                    return Err(VopError::BadDistance { row, col, value });
                }
            }
        }
        for row in 0..n {
            dist[row * n + row] = 0.0;
            for col in (row + 1)..n {
                let a = dist[row * n + col];
                let b = dist[col * n + row];
                if a != b {
                    // One finite and one infinite entry is a real asymmetry; the relative
                    // test would wave it through with an infinite scale.
                    let scale = a.max(b).max(1.0);
                    if !scale.is_finite() || (a - b).abs() > SYMMETRY_RTOL * scale {
                        return Err(VopError::Asymmetric { row, col, a, b });
                    }
                    let m = a.max(b);
                    dist[row * n + col] = m;
                    dist[col * n + row] = m;
                }
            }
        }
        if let Some((node, &value)) =
            prizes.iter().enumerate().find(|&(_, &p)| !(p.is_finite() && p >= 0.0))
        {
            return Err(VopError::BadPrize { node, value });
        }
        if source >= n {
            return Err(VopError::SourceOutOfRange { node: source, n });
        }
        if sinks.is_empty() {
            return Err(VopError::NoSinks);
        }
        let mut is_sink = vec![false; n];
        for &sink in &sinks {
            if sink >= n {
                return Err(VopError::SinkOutOfRange { sink, n });
            }
            if sink == source {
                return Err(VopError::SourceIsSink { node: source });
            }
            if is_sink[sink] {
                return Err(VopError::DuplicateSink { sink });
            }
            is_sink[sink] = true;
        }
        if prizes[source] != 0.0 {
            return Err(VopError::PrizeOnEndpoint {
                node: source,
                value: prizes[source],
                role: "the source",
            });
        }
        if let Some(&sink) = sinks.iter().find(|&&s| prizes[s] != 0.0) {
            return Err(VopError::PrizeOnEndpoint {
                node: sink,
                value: prizes[sink],
                role: "a sink",
            });
        }
        if budget.is_nan() {
            return Err(VopError::BadBudget);
        }
        let prize_nodes =
            (0..n).filter(|&v| prizes[v] > 0.0 && v != source && !is_sink[v]).collect();
        let mut sinks_by_distance = sinks.clone();
        sinks_by_distance.sort_by(|&a, &b| {
            dist[source * n + a].total_cmp(&dist[source * n + b]).then(a.cmp(&b))
        });
        Ok(Self { n, dist, source, sinks, prizes, budget, prize_nodes, sinks_by_distance })
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a valid instance has at least a source and a sink.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Distance from `a` to `b` (symmetric; `f64::INFINITY` = unreachable).
    ///
    /// # Panics
    /// If either index is out of range.
    #[inline]
    pub fn dist(&self, a: usize, b: usize) -> f64 {
        self.dist[a * self.n + b]
    }

    /// The start node.
    pub fn source(&self) -> usize {
        self.source
    }

    /// The end nodes, in the order given.
    pub fn sinks(&self) -> &[usize] {
        &self.sinks
    }

    /// Sinks ordered by direct distance from the source, ties by index: the order in which
    /// [`solve`] tries them.
    pub fn sinks_by_distance(&self) -> &[usize] {
        &self.sinks_by_distance
    }

    /// Prize of every node.
    pub fn prizes(&self) -> &[f64] {
        &self.prizes
    }

    /// Nodes with a positive prize (the only nodes a route visits between its ends),
    /// ascending.
    pub fn prize_nodes(&self) -> &[usize] {
        &self.prize_nodes
    }

    /// The length limit.
    pub fn budget(&self) -> f64 {
        self.budget
    }

    /// Replaces the budget, keeping everything else (the simulation re-solves the same
    /// geometry as time passes).
    ///
    /// # Errors
    /// [`VopError::BadBudget`] if `budget` is NaN; the instance is unchanged then.
    pub fn set_budget(&mut self, budget: f64) -> Result<(), VopError> {
        if budget.is_nan() {
            return Err(VopError::BadBudget);
        }
        self.budget = budget;
        Ok(())
    }

    /// Gives back the (symmetrised) row-major matrix so its allocation can be reused.
    pub fn into_distances(self) -> Vec<f64> {
        self.dist
    }

    /// Length of a node sequence: the sum of the matrix entries along it (0 for fewer than
    /// two nodes). Summed front to back, the order every solver here uses.
    pub fn route_length(&self, route: &[usize]) -> f64 {
        route.windows(2).map(|w| self.dist(w[0], w[1])).sum()
    }

    /// Total prize of a node sequence, summed front to back.
    pub fn route_prize(&self, route: &[usize]) -> f64 {
        route.iter().map(|&v| self.prizes[v]).sum()
    }

    /// Whether `length` is a usable route length: finite and within the budget.
    #[inline]
    pub fn fits(&self, length: f64) -> bool {
        length.is_finite() && length <= self.budget
    }

    /// Whether `route` is a valid route of this instance: source first, one sink last,
    /// distinct prize nodes between, length within budget. The property every solver's
    /// answer has; exposed for tests and callers who edit routes.
    pub fn is_valid_route(&self, route: &[usize]) -> bool {
        let (Some(&first), Some(&last)) = (route.first(), route.last()) else {
            return false;
        };
        if route.len() < 2 || first != self.source || !self.sinks.contains(&last) {
            return false;
        }
        let mut seen = vec![false; self.n];
        for &v in &route[1..route.len() - 1] {
            if v >= self.n || seen[v] || self.prize_nodes.binary_search(&v).is_err() {
                return false;
            }
            seen[v] = true;
        }
        self.fits(self.route_length(route))
    }
}

/// How a [`Solution`] was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RouteKind {
    /// A route within the budget (from [`solve`], [`solve_exact`] or [`plan_detour`]).
    Budgeted,
    /// No route fits the budget; this is the nearest sink alone, reachable within budget
    /// plus slack (only from [`plan_detour`]).
    Slack,
}

/// A route and what it is worth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// Budgeted route or slack fallback.
    pub kind: RouteKind,
    /// Node indices: the source, the prize nodes in visiting order, the sink.
    pub route: Vec<usize>,
    /// Sum of the prizes collected.
    pub prize: f64,
    /// Route length, in the unit of the distances.
    pub length: f64,
}

impl Solution {
    /// The node to head for first: the first prize node, or the sink when there is none.
    ///
    /// # Panics
    /// If `route` has fewer than two nodes (never for a solver's answer).
    pub fn first_waypoint(&self) -> usize {
        self.route[1]
    }

    /// The sink the route ends at.
    ///
    /// # Panics
    /// If `route` is empty (never for a solver's answer).
    pub fn sink(&self) -> usize {
        self.route[self.route.len() - 1]
    }
}

/// Orders two candidate routes, better first: higher prize, then shorter length, then the
/// lexicographically smaller node sequence. `Ordering::Less` means `a` is better.
pub(crate) fn compare_routes(
    a_prize: f64,
    a_length: f64,
    a_route: &[usize],
    b_prize: f64,
    b_length: f64,
    b_route: &[usize],
) -> Ordering {
    b_prize
        .total_cmp(&a_prize)
        .then(a_length.total_cmp(&b_length))
        .then_with(|| a_route.cmp(b_route))
}

/// The detour decision of SPEC §6 with its slack fallback, using a fresh workspace; see
/// [`VopWorkspace::plan_detour`].
pub fn plan_detour(instance: &VopInstance, options: &SolveOptions, slack: f64) -> Option<Solution> {
    VopWorkspace::new().plan_detour(instance, options, slack)
}

impl VopWorkspace {
    /// The detour decision of SPEC §6: the heuristic route ([`RouteKind::Budgeted`]) when
    /// one fits the budget; otherwise, if a sink is reachable directly within
    /// `budget + slack`, the route `source → nearest sink` ([`RouteKind::Slack`], ties by
    /// index); otherwise `None` (the caller tries another teammate or explores normally).
    ///
    /// A negative or NaN `slack` counts as 0, so the fallback then never fires.
    ///
    /// # Complexity
    /// That of [`VopWorkspace::solve`], plus `O(sinks)` for the fallback.
    pub fn plan_detour(
        &mut self,
        instance: &VopInstance,
        options: &SolveOptions,
        slack: f64,
    ) -> Option<Solution> {
        if let Some(solution) = self.solve(instance, options) {
            return Some(solution);
        }
        let slack = if slack > 0.0 { slack } else { 0.0 };
        let limit = instance.budget() + slack;
        // `sinks_by_distance` starts with the nearest sink (ties by index), so checking it
        // alone decides whether any sink is reachable within the limit.
        let sink = *instance.sinks_by_distance().first()?;
        let length = instance.dist(instance.source(), sink);
        (length.is_finite() && length <= limit).then(|| Solution {
            kind: RouteKind::Slack,
            route: vec![instance.source(), sink],
            prize: 0.0,
            length,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_instance(budget: f64) -> VopInstance {
        // Nodes on a line at x = 0 (source), 1, 2 (prizes), 3 (sink).
        let points = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]];
        VopInstance::from_coordinates(&points, 0, vec![3], vec![0.0, 1.0, 2.0, 0.0], budget)
            .unwrap()
    }

    #[test]
    fn validation_names_the_field() {
        let d = vec![0.0; 25];
        let e = VopInstance::new(d.clone(), 0, vec![4], vec![0.0; 4], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "prizes has 4 entries, expected 5");
        let e = VopInstance::new(d.clone(), 0, vec![7], vec![0.0; 5], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "sink 7 out of range (5 nodes)");
        let e = VopInstance::new(d.clone(), 9, vec![1], vec![0.0; 5], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "source 9 out of range (5 nodes)");
        let e = VopInstance::new(d.clone(), 0, vec![], vec![0.0; 5], 1.0).unwrap_err();
        assert_eq!(e, VopError::NoSinks);
        let e = VopInstance::new(d.clone(), 0, vec![2, 2], vec![0.0; 5], 1.0).unwrap_err();
        assert_eq!(e, VopError::DuplicateSink { sink: 2 });
        let e = VopInstance::new(d.clone(), 0, vec![0], vec![0.0; 5], 1.0).unwrap_err();
        assert_eq!(e, VopError::SourceIsSink { node: 0 });
        let e = VopInstance::new(d.clone(), 0, vec![1], vec![0.0; 5], f64::NAN).unwrap_err();
        assert_eq!(e, VopError::BadBudget);
        let e = VopInstance::new(d.clone(), 0, vec![1], vec![0.0, 3.0, 0.0, 0.0, 0.0], 1.0)
            .unwrap_err();
        assert_eq!(e.to_string(), "prizes[1] is 3 but node 1 is a sink, which carries no prize");
        let e = VopInstance::new(d.clone(), 0, vec![1], vec![0.0, 0.0, -1.0, 0.0, 0.0], 1.0)
            .unwrap_err();
        assert_eq!(e, VopError::BadPrize { node: 2, value: -1.0 });
        let e = VopInstance::new(vec![0.0; 7], 0, vec![1], vec![0.0; 3], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "distances has 7 entries, expected 9 (3 x 3)");

        let mut bad = d.clone();
        bad[5 + 3] = -2.0;
        let e = VopInstance::new(bad, 0, vec![1], vec![0.0; 5], 1.0).unwrap_err();
        assert!(matches!(e, VopError::BadDistance { row: 1, col: 3, .. }), "{e}");
        let mut nan = d.clone();
        nan[2] = f64::NAN;
        let e = VopInstance::new(nan, 0, vec![1], vec![0.0; 5], 1.0).unwrap_err();
        assert!(matches!(e, VopError::BadDistance { row: 0, col: 2, .. }), "{e}");
        let mut asym = d.clone();
        asym[1] = 2.0;
        let e = VopInstance::new(asym, 0, vec![1], vec![0.0; 5], 1.0).unwrap_err();
        assert!(matches!(e, VopError::Asymmetric { row: 0, col: 1, .. }), "{e}");
        let mut half_inf = d.clone();
        half_inf[3 * 5 + 4] = f64::INFINITY;
        let e = VopInstance::new(half_inf, 0, vec![1], vec![0.0; 5], 1.0).unwrap_err();
        assert!(matches!(e, VopError::Asymmetric { row: 3, col: 4, .. }), "{e}");
        let e = VopInstance::from_rows(&[vec![0.0, 1.0], vec![1.0]], 0, vec![1], vec![0.0; 2], 1.0)
            .unwrap_err();
        assert_eq!(e.to_string(), "distances row 1 has 1 entries, expected 2");
        let e = VopInstance::from_coordinates(
            &[[0.0, 0.0], [f64::INFINITY, 1.0]],
            0,
            vec![1],
            vec![0.0; 2],
            1.0,
        )
        .unwrap_err();
        assert!(matches!(e, VopError::BadCoordinate { index: 1, .. }), "{e}");
    }

    #[test]
    fn rounding_asymmetry_is_accepted_and_symmetrised_upwards() {
        let a = 10.0;
        let b = 10.0 + 1e-12;
        let d = vec![0.0, a, b, 0.0];
        let inst = VopInstance::new(d, 0, vec![1], vec![0.0; 2], 20.0).unwrap();
        assert_eq!(inst.dist(0, 1), b);
        assert_eq!(inst.dist(1, 0), b);
    }

    #[test]
    fn infinite_distances_are_allowed() {
        let inf = f64::INFINITY;
        let d = vec![0.0, inf, inf, 0.0];
        let inst = VopInstance::new(d, 0, vec![1], vec![0.0; 2], 1e9).unwrap();
        assert!(!inst.fits(inst.dist(0, 1)));
        assert_eq!(solve(&inst, &SolveOptions::default()), None);
    }

    #[test]
    fn route_validity_checks_every_rule() {
        let inst = line_instance(3.0);
        assert!(inst.is_valid_route(&[0, 1, 2, 3]));
        assert!(inst.is_valid_route(&[0, 3]));
        assert!(!inst.is_valid_route(&[1, 2, 3]), "must start at the source");
        assert!(!inst.is_valid_route(&[0, 1, 2]), "must end at a sink");
        assert!(!inst.is_valid_route(&[0, 2, 1, 3]), "length 5 exceeds 3");
        assert!(!inst.is_valid_route(&[0, 1, 1, 3]), "repeats a node");
        assert!(!inst.is_valid_route(&[0]), "too short");
        assert!(!inst.is_valid_route(&[]), "empty");
    }

    #[test]
    fn slack_fallback_fires_exactly_when_no_route_fits_but_a_sink_is_near() {
        let opts = SolveOptions::default();
        // Budget 3 fits the whole line: a budgeted route with both prizes.
        let s = plan_detour(&line_instance(3.0), &opts, 1.0).unwrap();
        assert_eq!(s.kind, RouteKind::Budgeted);
        assert_eq!(s.route, vec![0, 1, 2, 3]);
        assert_eq!(s.prize, 3.0);
        // Budget 2.5 < 3 = distance to the sink: slack 0.5 reaches it exactly.
        let s = plan_detour(&line_instance(2.5), &opts, 0.5).unwrap();
        assert_eq!(s.kind, RouteKind::Slack);
        assert_eq!(s.route, vec![0, 3]);
        assert_eq!((s.prize, s.length), (0.0, 3.0));
        // Slack 0.4 falls short, and negative or NaN slack never helps.
        assert_eq!(plan_detour(&line_instance(2.5), &opts, 0.4), None);
        assert_eq!(plan_detour(&line_instance(3.0 - 1e-9), &opts, -5.0), None);
        assert_eq!(plan_detour(&line_instance(2.9), &opts, f64::NAN), None);
    }

    #[test]
    fn slack_fallback_picks_the_nearest_sink_by_index_on_ties() {
        // Source at the origin, sinks 1 and 2 both at distance 5, sink 3 at 4 (nearest).
        let points = [[0.0, 0.0], [5.0, 0.0], [0.0, 5.0], [-4.0, 0.0]];
        let inst =
            VopInstance::from_coordinates(&points, 0, vec![2, 1, 3], vec![0.0; 4], 1.0).unwrap();
        assert_eq!(inst.sinks_by_distance(), &[3, 1, 2]);
        let s = plan_detour(&inst, &SolveOptions::default(), 3.0).unwrap();
        assert_eq!((s.kind, s.route), (RouteKind::Slack, vec![0, 3]));
        let points = [[0.0, 0.0], [5.0, 0.0], [0.0, 5.0]];
        let inst =
            VopInstance::from_coordinates(&points, 0, vec![2, 1], vec![0.0; 3], 1.0).unwrap();
        let s = plan_detour(&inst, &SolveOptions::default(), 4.0).unwrap();
        assert_eq!(s.route, vec![0, 1]);
    }

    #[test]
    fn first_waypoint_is_the_first_frontier_or_the_sink() {
        let inst = line_instance(3.0);
        let s = solve(&inst, &SolveOptions::default()).unwrap();
        assert_eq!(s.first_waypoint(), 1);
        assert_eq!(s.sink(), 3);
        let s = plan_detour(&line_instance(2.0), &SolveOptions::default(), 1.0).unwrap();
        assert_eq!(s.first_waypoint(), 3);
    }
}
