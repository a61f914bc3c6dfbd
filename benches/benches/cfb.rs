//! Criterion bench of edge current-flow betweenness on lattice-like graphs: a seeded
//! 8-connected 45 × 45 grid with a quarter of its cells removed at random, cut down to its
//! largest connected component (about 1 500 nodes), and the full 55 × 55 8-connected grid
//! (3 025 nodes, the size of a mid-sized map's free space). It measures the whole
//! `edge_current_flow_betweenness` call (validation, ordering, factorisation, grounded
//! inverse, pair sums), not the graph construction.
//!
//! Run with `cargo bench -p mace-benches --bench cfb`.

use criterion::{Criterion, criterion_group, criterion_main};
use mace_core::connectivity::edge_current_flow_betweenness;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Duration;

const SEED: u64 = 0x00CF_B000;

/// Node count and edge list of the largest connected component of a `SIDE × SIDE`
/// 8-connected grid with `removed_fraction` of its cells removed by a seeded RNG, with nodes
/// renumbered in row-major order like a map's free cells.
fn lattice_graph<const SIDE: usize>(removed_fraction: f64) -> (usize, Vec<(usize, usize)>) {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let kept: Vec<bool> = (0..SIDE * SIDE).map(|_| !rng.random_bool(removed_fraction)).collect();
    let neighbours = |cell: usize| {
        let (row, col) = ((cell / SIDE) as isize, (cell % SIDE) as isize);
        let mut out = Vec::with_capacity(8);
        for (dr, dc) in [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)] {
            let (r, c) = (row + dr, col + dc);
            if (0..SIDE as isize).contains(&r) && (0..SIDE as isize).contains(&c) {
                let other = r as usize * SIDE + c as usize;
                if kept[other] {
                    out.push(other);
                }
            }
        }
        out
    };

    // Label components by flood fill and keep the largest (ties to the lowest label).
    let mut component = vec![usize::MAX; SIDE * SIDE];
    let mut sizes = Vec::new();
    for start in 0..SIDE * SIDE {
        if !kept[start] || component[start] != usize::MAX {
            continue;
        }
        let label = sizes.len();
        let mut stack = vec![start];
        component[start] = label;
        let mut size = 0;
        while let Some(cell) = stack.pop() {
            size += 1;
            for other in neighbours(cell) {
                if component[other] == usize::MAX {
                    component[other] = label;
                    stack.push(other);
                }
            }
        }
        sizes.push(size);
    }
    let largest = (0..sizes.len()).max_by_key(|&label| (sizes[label], usize::MAX - label));
    let largest = largest.expect("the seeded grid keeps some cells");

    let mut node_of_cell = vec![usize::MAX; SIDE * SIDE];
    let mut n_nodes = 0;
    for cell in 0..SIDE * SIDE {
        if component[cell] == largest {
            node_of_cell[cell] = n_nodes;
            n_nodes += 1;
        }
    }
    let mut edges = Vec::new();
    for cell in 0..SIDE * SIDE {
        if component[cell] != largest {
            continue;
        }
        for other in neighbours(cell) {
            if other > cell {
                edges.push((node_of_cell[cell], node_of_cell[other]));
            }
        }
    }
    (n_nodes, edges)
}

fn bench_cfb(c: &mut Criterion) {
    for (label, (n_nodes, edges)) in
        [("holed_45x45", lattice_graph::<45>(0.25)), ("full_55x55", lattice_graph::<55>(0.0))]
    {
        let name = format!("edge_cfb_{label}_{n_nodes}_nodes_{}_edges", edges.len());
        c.bench_function(&name, |b| {
            b.iter(|| edge_current_flow_betweenness(black_box(n_nodes), black_box(&edges)))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    targets = bench_cfb
}
criterion_main!(benches);
