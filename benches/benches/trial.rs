//! Criterion benches of one whole trial on the shipped `maze` map per strategy (seed 0, the
//! shipped config, no observer): everything a step does, end to end — and of the first 200
//! steps of a MACE trial on `urban`, to read the cost of one step off.
//!
//! Run with `cargo bench -p mace-benches --bench trial`.

use criterion::{Criterion, criterion_group, criterion_main};
use mace_core::mapgen::generate_shipped;
use mace_sim::{SimConfig, Strategy, Trial, start_cell};
use std::hint::black_box;
use std::time::Duration;

const MAZE_CONFIG: &str = include_str!("../../configs/maze.yaml");

fn trial(c: &mut Criterion) {
    let truth = generate_shipped("maze").expect("shipped map");
    let cfg = SimConfig::from_yaml(MAZE_CONFIG).expect("shipped config");
    let start = start_cell(&truth, 0).expect("free cell");
    let mut group = c.benchmark_group("trial_maze_seed0");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_millis(100));
    for strategy in Strategy::ALL {
        group.bench_function(strategy.name(), |b| {
            b.iter(|| {
                let t = Trial::new("maze", &truth, start, &cfg, strategy, 0).expect("valid trial");
                black_box(t.run(&mut ()))
            })
        });
    }
    group.finish();

    let urban = generate_shipped("urban").expect("shipped map");
    let ucfg =
        SimConfig::from_yaml(include_str!("../../configs/urban.yaml")).expect("shipped config");
    let ustart = start_cell(&urban, 0).expect("free cell");
    let mut group = c.benchmark_group("steps_urban_seed0");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_millis(100));
    group.throughput(criterion::Throughput::Elements(200));
    group.bench_function("mace_first_200_steps", |b| {
        b.iter(|| {
            let mut t =
                Trial::new("urban", &urban, ustart, &ucfg, Strategy::Mace, 0).expect("valid trial");
            for _ in 0..200 {
                t.step(&mut ());
            }
            black_box(t.step_count())
        })
    });
    group.finish();
}

criterion_group!(benches, trial);
criterion_main!(benches);
