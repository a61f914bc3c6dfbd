//! Criterion benches of planning on the shipped maps: building `G_move` on the true `tunnels`
//! map, building the whole `G_comm` from visible sets, the exact communication-point
//! wavefront (Eq. 5) between two far-apart centroids, which queries `G_comm` lazily, and the
//! frontier kernels on a half-explored `urban` belief (the incremental tracker update after a
//! LiDAR scan, and grouping the frontier cells into frontiers), and `G_move` on that belief.
//!
//! Run with `cargo bench -p mace-benches --bench planning`.

use criterion::{Criterion, criterion_group, criterion_main};
use mace_core::comm::CommModel;
use mace_core::corridor::{CommNeighbourMemo, CorridorScratch, solve_comm_points};
use mace_core::frontier::{FrontierParams, FrontierScratch, FrontierTracker, extract_frontiers};
use mace_core::grid::{BeliefGrid, Cell, Truth};
use mace_core::mapgen::generate_shipped;
use mace_core::planning_graph::PlanningGraph;
use mace_core::sensing::sense;
use mace_core::visibility::FovScratch;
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
    let mut memo = CommNeighbourMemo::for_graph(&graph);
    assert!(solve_comm_points(&graph, &model, &blocked, a, z, &mut scratch, &mut memo).is_some());
    // Cold: every solve starts with an empty neighbourhood memo, as the first pair of an
    // encounter does.
    group.bench_function("comm_points_far_apart", |b| {
        b.iter(|| {
            memo.reset(&graph);
            black_box(solve_comm_points(&graph, &model, &blocked, a, z, &mut scratch, &mut memo))
        })
    });
    // Warm: the memo already holds the neighbourhoods, as for the later pairs of an
    // encounter whose wavefronts cross the same vertices.
    memo.reset(&graph);
    solve_comm_points(&graph, &model, &blocked, a, z, &mut scratch, &mut memo);
    group.bench_function("comm_points_far_apart_warm_memo", |b| {
        b.iter(|| {
            black_box(solve_comm_points(&graph, &model, &blocked, z, a, &mut scratch, &mut memo))
        })
    });
    let mid = graph.nearest_vertex([250.0, 175.0]).expect("vertices");
    group.bench_function("comm_points_near", |b| {
        b.iter(|| {
            memo.reset(&graph);
            let next = (mid + 1) % n;
            black_box(solve_comm_points(
                &graph,
                &model,
                &blocked,
                mid,
                next,
                &mut scratch,
                &mut memo,
            ))
        })
    });
    group.finish();
}

fn frontiers(c: &mut Criterion) {
    let truth = generate_shipped("urban").expect("shipped map");
    let geom = *truth.geometry();
    // A belief built by scanning from free cells on a coarse lattice over the left half.
    let mut belief = BeliefGrid::unknown(geom);
    let mut fov = FovScratch::new();
    for y in (10..geom.height() as i32).step_by(40) {
        for x in (10..geom.width() as i32 / 2).step_by(40) {
            let p = Cell::new(x, y);
            if truth.is_free(p) {
                sense(&truth, &mut belief, p, 200.0, &mut fov, |_, _| ());
            }
        }
    }
    // G_move on that belief, as MACE builds it at an encounter (unknown blocks). The scans'
    // known areas touch only in places, so the lattice alone leaves pieces and bridging
    // does its full work: its unreached-cell pass and the nearest-vertex search.
    let mut group = c.benchmark_group("planning_graph_urban_belief");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(300));
    let known_free = |i: usize| belief.at(i) == mace_core::Belief::Free;
    group.bench_function("g_move_build_5m_half_known", |b| {
        b.iter(|| black_box(PlanningGraph::build(&geom, known_free, 5)))
    });
    group.finish();
    let tracker = FrontierTracker::from_belief(&belief);
    let params = FrontierParams { min_cells: 4, max_extent_cells: 20.0 };
    let mut group = c.benchmark_group("frontiers_urban");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(300));
    let mut scratch = FrontierScratch::default();
    let mut out = Vec::new();
    group.bench_function("extract_frontiers_half_known", |b| {
        b.iter(|| {
            extract_frontiers(&belief, &tracker, &params, &mut scratch, &mut out);
            black_box(out.len())
        })
    });
    // One more LiDAR scan into the half-known belief, with its tracker updates.
    let p = (0..geom.len())
        .map(|i| geom.cell(i))
        .find(|&c| c.x > 300 && truth.is_free(c) && belief.get(c) == Some(mace_core::Belief::Free))
        .expect("a known free cell to the right");
    group.bench_function("scan_and_update_tracker", |b| {
        b.iter_batched(
            || (belief.clone(), tracker.clone()),
            |(mut bel, mut tr)| {
                let mut changed = Vec::new();
                sense(&truth, &mut bel, p, 200.0, &mut fov, |i, _| changed.push(i));
                for &i in &changed {
                    tr.on_change(&bel, i);
                }
                black_box(tr.len())
            },
            criterion::BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, planning, frontiers);
criterion_main!(benches);
