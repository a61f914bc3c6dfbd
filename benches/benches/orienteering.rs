//! Criterion bench of the VOP heuristic on the size the simulation meets at a communication
//! window: 50 frontiers and 3 corridor sinks, Euclidean in a 200 m x 200 m square; and on the
//! 40 scored instances of `mace_core::orienteering::random` (14 frontiers, 3 sinks), the
//! family the quality test compares with the exact optimum. It does not bench the exact
//! solver, which the simulation never calls.
//!
//! Run: `cargo bench -p mace-benches --bench orienteering`.

use criterion::{Criterion, criterion_group, criterion_main};
use mace_core::orienteering::random::{SCORED_INSTANCES, scored_instances};
use mace_core::orienteering::{SolveOptions, VopInstance, VopWorkspace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Duration;

const FRONTIERS: usize = 50;
const SINKS: usize = 3;
const SIDE_M: f64 = 200.0;

/// Seeded instance: source in the south-west, frontiers uniform in the square, the sinks a
/// short corridor near the north-east corner, and a budget of the direct distance to the
/// corridor plus 250 m of detour, which admits roughly a third of the frontiers.
fn instance() -> (Vec<[f64; 2]>, Vec<f64>, Vec<usize>, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0fe7);
    let mut points = vec![[20.0, 20.0]];
    let mut prizes = vec![0.0];
    for _ in 0..FRONTIERS {
        points.push([rng.random_range(0.0..SIDE_M), rng.random_range(0.0..SIDE_M)]);
        prizes.push(rng.random_range(0.1..1.0));
    }
    for k in 0..SINKS {
        points.push([160.0 + 5.0 * k as f64, 175.0]);
        prizes.push(0.0);
    }
    let sinks: Vec<usize> = (FRONTIERS + 1..FRONTIERS + 1 + SINKS).collect();
    let direct_m = (points[sinks[0]][0] - points[0][0]).hypot(points[sinks[0]][1] - points[0][1]);
    (points, prizes, sinks, direct_m + 250.0)
}

fn bench_heuristic(c: &mut Criterion) {
    let (points, prizes, sinks, budget_m) = instance();
    let inst = VopInstance::from_coordinates(&points, 0, sinks.clone(), prizes.clone(), budget_m)
        .expect("the bench instance is valid");
    let options = SolveOptions::default();
    let mut workspace = VopWorkspace::new();
    // Say what is being timed, so the figure can be judged: how much of the instance the
    // route takes.
    if let Some(s) = workspace.solve(&inst, &options) {
        eprintln!(
            "orienteering bench: route visits {} of {FRONTIERS} frontiers, {:.1} of {:.1} m",
            s.route.len() - 2,
            s.length,
            budget_m
        );
    }

    let mut group = c.benchmark_group("orienteering");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    group.bench_function("solve_50_frontiers_3_sinks", |b| {
        b.iter(|| workspace.solve(black_box(&inst), black_box(&options)))
    });
    // Building (validating, symmetrising, sorting sinks) is part of every re-solve in the
    // simulation, so measure it together with the solve.
    let flat = inst.clone().into_distances();
    group.bench_function("build_and_solve_50_frontiers_3_sinks", |b| {
        b.iter(|| {
            let built = VopInstance::new(
                black_box(flat.clone()),
                0,
                sinks.clone(),
                prizes.clone(),
                budget_m,
            )
            .expect("the bench instance is valid");
            workspace.solve(&built, &options)
        })
    });
    // One iteration solves all 40 scored instances; divide by 40 for the time per solve.
    let family = scored_instances();
    group.bench_function(format!("solve_scored_family_{SCORED_INSTANCES}"), |b| {
        b.iter(|| {
            for inst in &family {
                black_box(workspace.solve(black_box(inst), &options));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench_heuristic);
criterion_main!(benches);
