//! Criterion benches of the kernels that dominate a trial on a fine map: the ROS map
//! `../shared/maps/ros/depot.yaml` (604 x 307 cells of 0.05 m), with the ranges of the
//! defaults scaled for it (`SimConfig::scaled_for`): the LiDAR sensor (200 m, the whole map)
//! into an empty belief and where the cells in view are known, cell by cell and on bit planes
//! as a trial senses (`belief_bits::sense_bits`), the information-gain ray cast (the scaled 5.75 m = 115 cells) at 16
//! frontier-like cells of a half-known belief (cell by cell, from the belief's bit planes as
//! the gain cache casts it on 1 m maps, and on blocks of `gain_cell_m` as it casts it on
//! finer maps), the robot's distance field over every believed-free cell,
//! frontier grouping on the half-known belief, and, for comparison, the same map resampled
//! to 0.1 m (`mace_core::resample::coarsen`, what `--cell-size 0.1` runs).
//!
//! Skips with a printed reason when `../shared/maps` is absent, unless
//! `MACE_REQUIRE_SHARED=1`, which makes that a failure.
//!
//! Run: `cargo bench -p mace-benches --bench fine` (about a minute).

use criterion::{Criterion, criterion_group, criterion_main};
use mace_core::belief_bits::{BeliefBits, TruthBits, UnknownBits, sense_bits};
use mace_core::coarse_gain::CoarseBelief;
use mace_core::distance_field::DistanceField;
use mace_core::formats::ros;
use mace_core::frontier::{FrontierParams, FrontierScratch, FrontierTracker, extract_frontiers};
use mace_core::grid::{Belief, BeliefGrid, Cell, Grid, TruthGrid};
use mace_core::sensing::{information_gain, sense};
use mace_core::visibility::FovScratch;
use mace_sim::SimConfig;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// The depot map, or `None` (after printing why) when the shared maps are absent and not
/// required.
fn depot() -> Option<TruthGrid> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = root.join("../shared/maps/ros");
    let yaml = dir.join("depot.yaml");
    if !yaml.is_file() {
        if std::env::var("MACE_REQUIRE_SHARED").as_deref() == Ok("1") {
            panic!("MACE_REQUIRE_SHARED=1 but {} is absent", yaml.display());
        }
        println!(
            "skipped: {} is absent (set MACE_REQUIRE_SHARED=1 to fail instead)",
            yaml.display()
        );
        return None;
    }
    let meta = ros::RosMapMeta::parse(&std::fs::read_to_string(&yaml).expect("depot.yaml"))
        .expect("depot.yaml parses");
    let bytes = std::fs::read(dir.join(&meta.image)).expect("depot image");
    Some(ros::truth_from_image(&meta, &bytes).expect("depot image decodes"))
}

/// The truly free cell nearest to `target` satisfying `keep` (ties to the lowest index).
fn nearest_free(truth: &TruthGrid, target: Cell, keep: impl Fn(Cell) -> bool) -> Cell {
    let geom = truth.geometry();
    (0..truth.len())
        .map(|i| geom.cell(i))
        .filter(|&c| truth.is_free(c) && keep(c))
        .min_by_key(|&c| c.dist2_cells(target))
        .expect("the map has free cells")
}

/// A belief that knows the west half of the map exactly and nothing of the east half.
fn west_half_known(truth: &TruthGrid) -> BeliefGrid {
    let geom = *truth.geometry();
    let half = geom.width() as i32 / 2;
    let cells = (0..truth.len())
        .map(|i| if geom.cell(i).x < half { Belief::from(truth.at(i)) } else { Belief::Unknown })
        .collect();
    Grid::from_cells(geom, cells).expect("same size as the truth")
}

/// The kernels on one map with the ranges `cfg` gives, named `<label>/<kernel>`.
fn bench_map(c: &mut Criterion, label: &str, truth: &TruthGrid, cfg: &SimConfig) {
    let geom = *truth.geometry();
    let res = geom.resolution_m();
    let lidar = cfg.lidar_range_m / res;
    let gain = cfg.gain_range_m / res;
    let centre = Cell::new(geom.width() as i32 / 2, geom.height() as i32 / 2);
    let start = nearest_free(truth, centre, |_| true);
    let mut fov = FovScratch::new();
    let empty = BeliefGrid::unknown(geom);
    let half_known = west_half_known(truth);
    let half = geom.width() as i32 / 2;
    let gain_points: Vec<Cell> = (0..16)
        .map(|k| {
            let y = (geom.height() as i32 * (2 * k + 1)) / 32;
            nearest_free(truth, Cell::new(half - 1, y), |c| c.x < half)
        })
        .collect();
    let tracker = FrontierTracker::from_belief(&half_known);
    let params = FrontierParams {
        min_cells: cfg.frontier.min_cells,
        max_extent_cells: cfg.frontier.max_extent_m / res,
    };
    let mut scratch = FrontierScratch::default();
    let mut frontiers = Vec::new();
    extract_frontiers(&half_known, &tracker, &params, &mut scratch, &mut frontiers);
    let known_free = |i: usize| half_known.cells()[i] == Belief::Free;
    let field_source = nearest_free(truth, Cell::new(half / 2, centre.y), |c| c.x < half);
    let mut field = DistanceField::new(&geom);
    field.compute(known_free, &[field_source], None);
    eprintln!(
        "fine bench {label}: {}x{} cells of {res} m, LiDAR {lidar} cells, gain {gain} cells, \
         {} frontier cells in {} frontiers, {} cells in the field",
        geom.width(),
        geom.height(),
        tracker.len(),
        frontiers.len(),
        field.reached().count()
    );

    let mut group = c.benchmark_group(label);
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    group.bench_function("sense_empty_belief", |b| {
        b.iter_batched_ref(
            || empty.clone(),
            |belief| sense(truth, belief, black_box(start), lidar, &mut fov, |_, _| ()),
            criterion::BatchSize::LargeInput,
        )
    });
    // On bit planes, as a trial senses: the truth's occupied cells and the cells the
    // belief may not know yet.
    let truth_bits = TruthBits::new(truth);
    let all_unknown = UnknownBits::all(&geom);
    group.bench_function("sense_bits_empty_belief", |b| {
        b.iter_batched_ref(
            || empty.clone(),
            |belief| {
                sense_bits(
                    truth,
                    &truth_bits,
                    belief,
                    &all_unknown,
                    black_box(start),
                    lidar,
                    &mut fov,
                    |_, _| (),
                )
            },
            criterion::BatchSize::LargeInput,
        )
    });
    // Where a robot senses most steps: the cells in view are known already.
    let mut known_here = empty.clone();
    let mut known_bits = UnknownBits::all(&geom);
    sense(truth, &mut known_here, start, lidar, &mut fov, |i, _| known_bits.known(i));
    group.bench_function("sense_known_surroundings", |b| {
        b.iter(|| sense(truth, &mut known_here, black_box(start), lidar, &mut fov, |_, _| ()))
    });
    group.bench_function("sense_bits_known_surroundings", |b| {
        b.iter(|| {
            sense_bits(
                truth,
                &truth_bits,
                &mut known_here,
                &known_bits,
                black_box(start),
                lidar,
                &mut fov,
                |_, _| (),
            )
        })
    });
    group.bench_function("information_gain_half_known_x16", |b| {
        b.iter(|| {
            gain_points
                .iter()
                .map(|&p| information_gain(&half_known, black_box(p), gain, &mut fov))
                .sum::<u32>()
        })
    });
    let half_bits = BeliefBits::from_belief(&half_known);
    group.bench_function("information_gain_bits_half_known_x16", |b| {
        b.iter(|| {
            gain_points
                .iter()
                .map(|&p| half_bits.information_gain(black_box(p), gain, &mut fov))
                .sum::<u32>()
        })
    });
    // On blocks of `gain_cell_m` (0.2 m on depot at 0.05 m, 4 x 4 cells), as the gain cache
    // casts it on maps finer than 1 m; exact (the bits again) when the config casts on cells.
    let factor = ((cfg.gain_cell_m / res).round() as u32).max(1);
    let mut half_blocks = CoarseBelief::unknown(&geom, factor);
    for (i, &state) in half_known.cells().iter().enumerate() {
        half_blocks.learn(i, state);
    }
    group.bench_function("information_gain_blocks_half_known_x16", |b| {
        b.iter(|| {
            gain_points
                .iter()
                .map(|&p| half_blocks.information_gain(black_box(p), gain, &mut fov))
                .sum::<u32>()
        })
    });
    group.bench_function("distance_field_half_known", |b| {
        b.iter(|| field.compute(known_free, black_box(&[field_source]), None))
    });
    group.bench_function("extract_frontiers_half_known", |b| {
        b.iter(|| {
            extract_frontiers(&half_known, &tracker, &params, &mut scratch, &mut frontiers);
            frontiers.len()
        })
    });
    group.finish();
}

fn bench_fine(c: &mut Criterion) {
    let Some(truth) = depot() else { return };
    let g = *truth.geometry();
    let cfg = SimConfig::scaled_for(g.extent_m(), g.resolution_m());
    bench_map(c, "depot_0.05m", &truth, &cfg);
    let coarse = mace_core::resample::coarsen(&truth, 0.1).expect("0.1 m is coarser");
    let gc = *coarse.geometry();
    let cfg = SimConfig::scaled_for(gc.extent_m(), gc.resolution_m());
    bench_map(c, "depot_resampled_0.1m", &coarse, &cfg);
}

criterion_group!(benches, bench_fine);
criterion_main!(benches);
