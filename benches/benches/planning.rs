//! Criterion benches of the planning graphs on the shipped `tunnels` map: building `G_move`
//! on the true map, building the whole `G_comm` from visible sets, and the exact
//! communication-point wavefront (Eq. 5) between two far-apart centroids, which queries
//! `G_comm` lazily.
//!
//! Run with `cargo bench -p mace-benches --bench planning`.

use criterion::{Criterion, criterion_group, criterion_main};
use mace_core::comm::CommModel;
use mace_core::corridor::{CorridorScratch, solve_comm_points};
use mace_core::grid::{Cell, Truth};
use mace_core::mapgen::generate_shipped;
use mace_core::planning_graph::PlanningGraph;
use std::hint::black_box;
use std::time::Duration;

fn planning(c: &mut Criterion) {
    let truth = generate_shipped("tunnels").expect("shipped map");
    let free = |i: usize| truth.at(i) == Truth::Free;
    let blocked = |c: Cell| truth.is_blocked(c);
    let model = CommModel::LineOfSight { range_m: 200.0 };
    let mut group = c.benchmark_group("planning_graph_tunnels");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_millis(500));
    group.bench_function("g_move_build_5m", |b| {
        b.iter(|| black_box(PlanningGraph::build(truth.geometry(), free, 5)))
    });
    let graph = PlanningGraph::build(truth.geometry(), free, 5);
    group.bench_function("g_comm_all_edges_los200", |b| {
        b.iter(|| black_box(graph.comm_edges(&model, &blocked)))
    });
    // Two centroids in opposite corners of the network: the worst case for the wavefront.
    let n = graph.vertex_count() as u32;
    let a = graph.nearest_vertex([0.0, 0.0]).expect("vertices");
    let z = graph.nearest_vertex([500.0, 350.0]).expect("vertices");
    let mut scratch = CorridorScratch::default();
    assert!(solve_comm_points(&graph, &model, &blocked, a, z, &mut scratch).is_some());
    group.bench_function("comm_points_far_apart", |b| {
        b.iter(|| black_box(solve_comm_points(&graph, &model, &blocked, a, z, &mut scratch)))
    });
    let mid = graph.nearest_vertex([250.0, 175.0]).expect("vertices");
    group.bench_function("comm_points_near", |b| {
        b.iter(|| {
            black_box(solve_comm_points(&graph, &model, &blocked, mid, (mid + 1) % n, &mut scratch))
        })
    });
    group.finish();
}

criterion_group!(benches, planning);
criterion_main!(benches);
