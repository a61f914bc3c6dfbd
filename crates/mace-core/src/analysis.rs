//! Map connectivity analysis (paper Sec. V-D, SPEC §9): the ground-truth planning graphs,
//! current-flow betweenness of every `G_move` edge, the mean of the top 5 %, and
//! `P_encounter = |E_comm| / C(|V|, 2)`.
//!
//! Current-flow betweenness needs a connected graph, so it is computed on the largest
//! connected component of `G_move`. `G_move` has one component per free-space component
//! (bridged where the lattice alone is split, see [`crate::planning_graph`]), so on a map
//! whose free space is one area, like the shipped maps, that is all of it; `P_encounter`
//! counts the whole vertex set, as the paper defines it.

use crate::comm::CommModel;
use crate::connectivity::{
    ConnectivityError, edge_current_flow_betweenness, encounter_probability, top_fraction_mean,
};
use crate::grid::{Cell, TruthGrid};
use crate::planning_graph::PlanningGraph;
use petgraph::visit::EdgeRef;

/// The fraction of edges whose CFB values are averaged for the headline figure.
pub const TOP_FRACTION: f64 = 0.05;

/// Everything `mace analyze` reports about a map.
#[derive(Debug, Clone)]
pub struct MapAnalysis {
    /// The planning graphs' vertices and `G_move`.
    pub graph: PlanningGraph,
    /// `G_move` edges `(u, v)` in petgraph edge order.
    pub move_edges: Vec<(u32, u32)>,
    /// `G_comm` edges `(u, v)`, `u < v`, ascending.
    pub comm_edges: Vec<(u32, u32)>,
    /// CFB per `G_move` edge (same order as `move_edges`); `None` for edges outside the
    /// largest component.
    pub cfb: Vec<Option<f64>>,
    /// Vertices in the largest `G_move` component.
    pub component_vertices: usize,
    /// Mean of the top 5 % CFB values.
    pub cfb_top_mean: f64,
    /// `|E_comm| / C(|V|, 2)`.
    pub p_encounter: f64,
}

/// Why an analysis failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The map has too few vertices or the component is degenerate.
    #[error("current-flow betweenness: {0}")]
    Cfb(#[from] ConnectivityError),
}

impl MapAnalysis {
    /// Builds the graphs on the free cells of `truth` with lattice spacing `spacing_cells`
    /// and `model` for `G_comm` (walls block), then computes the metrics.
    ///
    /// # Complexity
    /// Graph construction `O(map + V · visible cells)`; CFB `O(n³ + m · n log n)` on the
    /// largest component with `n` vertices and `m` edges (see
    /// [`edge_current_flow_betweenness`]), with `n²` floats of memory.
    pub fn compute(
        truth: &TruthGrid,
        spacing_cells: u32,
        model: &CommModel,
    ) -> Result<Self, AnalysisError> {
        let graph = PlanningGraph::build(
            truth.geometry(),
            |i| truth.at(i) == crate::grid::Truth::Free,
            spacing_cells,
        );
        let blocked = |c: Cell| truth.is_blocked(c);
        let comm_edges = graph.comm_edges(model, &blocked);
        let g = graph.g_move();
        let move_edges: Vec<(u32, u32)> = g
            .edge_references()
            .map(|e| (e.source().index() as u32, e.target().index() as u32))
            .collect();
        // Largest connected component of G_move (ties: the one with the lowest vertex).
        let n = graph.vertex_count();
        let mut comp = vec![u32::MAX; n];
        let mut sizes = Vec::new();
        for s in 0..n {
            if comp[s] != u32::MAX {
                continue;
            }
            let id = sizes.len() as u32;
            let mut stack = vec![s];
            comp[s] = id;
            let mut size = 0;
            while let Some(u) = stack.pop() {
                size += 1;
                for v in g.neighbors(petgraph::graph::NodeIndex::new(u)) {
                    if comp[v.index()] == u32::MAX {
                        comp[v.index()] = id;
                        stack.push(v.index());
                    }
                }
            }
            sizes.push(size);
        }
        let best = (0..sizes.len())
            .max_by(|&a, &b| sizes[a].cmp(&sizes[b]).then(b.cmp(&a)))
            .map(|k| k as u32);
        let mut local = vec![usize::MAX; n];
        let mut count = 0;
        for v in 0..n {
            if Some(comp[v]) == best {
                local[v] = count;
                count += 1;
            }
        }
        let sub_edges: Vec<(usize, usize)> = move_edges
            .iter()
            .filter(|&&(u, _)| Some(comp[u as usize]) == best)
            .map(|&(u, v)| (local[u as usize], local[v as usize]))
            .collect();
        let values = edge_current_flow_betweenness(count, &sub_edges)?;
        let mut it = values.iter();
        let cfb: Vec<Option<f64>> = move_edges
            .iter()
            .map(|&(u, _)| if Some(comp[u as usize]) == best { it.next().copied() } else { None })
            .collect();
        Ok(Self {
            cfb_top_mean: top_fraction_mean(&values, TOP_FRACTION),
            p_encounter: encounter_probability(n, comm_edges.len()),
            component_vertices: count,
            graph,
            move_edges,
            comm_edges,
            cfb,
        })
    }

    /// The `G_move` edges in the top `fraction` of CFB values, with their value, highest first
    /// (ties: lower edge index).
    pub fn top_edges(&self, fraction: f64) -> Vec<(Cell, Cell, f64)> {
        let mut valued: Vec<(usize, f64)> =
            self.cfb.iter().enumerate().filter_map(|(k, v)| v.map(|v| (k, v))).collect();
        valued.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let k =
            ((valued.len() as f64 * fraction - 1e-9).ceil().max(1.0) as usize).min(valued.len());
        valued[..k]
            .iter()
            .map(|&(e, v)| {
                let (a, b) = self.move_edges[e];
                (self.graph.cell(a), self.graph.cell(b), v)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::ascii;

    #[test]
    fn a_bottleneck_carries_the_most_current() {
        // Two rooms joined by one corridor: the corridor edges carry all cross traffic.
        let map = ascii::parse(
            "
            ###################
            #.....#####.......#
            #.................#
            #.....#####.......#
            ###################
            ",
        )
        .unwrap();
        let a = MapAnalysis::compute(&map.truth, 2, &CommModel::LineOfSight { range_m: 100.0 })
            .unwrap();
        assert_eq!(a.component_vertices, a.graph.vertex_count());
        let top = a.top_edges(0.05);
        assert_eq!(top.len(), (a.move_edges.len() as f64 * 0.05).ceil() as usize);
        for (p, q, _) in top {
            assert!(
                (6..=11).contains(&p.x) || (6..=11).contains(&q.x),
                "top edge {p:?}-{q:?} is in the corridor"
            );
        }
        assert!(a.p_encounter > 0.0 && a.p_encounter <= 1.0);
        let n = a.graph.vertex_count() as f64;
        assert!((a.p_encounter - a.comm_edges.len() as f64 / (n * (n - 1.0) / 2.0)).abs() < 1e-12);
    }
}
