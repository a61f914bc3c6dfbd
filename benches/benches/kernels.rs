//! Criterion benches of the per-step kernels on the shipped `urban` map (600 x 500 cells,
//! 1 m per cell): the LiDAR sensor (`sense`, 200 m) into an empty belief and into one that
//! already knows the surroundings, cell by cell and on bit planes as a trial senses
//! (`belief_bits::sense_bits`), the information-gain ray cast (60 m) on a half-known
//! belief (cell by cell, and from the belief's bit planes as the gain cache casts it), the
//! integer distance field (`DistanceField::compute`) over every free cell, for
//! comparison the exact f64 Dijkstra of `paths`, and the field's incremental update
//! (`DistanceField::add_passable`) after a LiDAR scan reveals part of the unknown half of a
//! belief, next to recomputing that field. The map is generated in memory, so the bench
//! reads no file.
//!
//! Run: `cargo bench -p mace-benches --bench kernels` (about a minute).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use mace_core::belief_bits::{BeliefBits, TruthBits, UnknownBits, sense_bits};
use mace_core::distance_field::DistanceField;
use mace_core::grid::{Belief, BeliefGrid, Cell, Grid, TruthGrid};
use mace_core::mapgen::generate_shipped;
use mace_core::paths::{PathScratch, dijkstra};
use mace_core::sensing::{information_gain, sense};
use mace_core::visibility::FovScratch;
use std::hint::black_box;
use std::time::Duration;

const LIDAR_RANGE_CELLS: f64 = 200.0;
const GAIN_RANGE_CELLS: f64 = 60.0;

/// The truly free cell nearest to `target` satisfying `keep` (ties to the lowest index).
fn nearest_free(truth: &TruthGrid, target: Cell, keep: impl Fn(Cell) -> bool) -> Cell {
    let geom = truth.geometry();
    (0..truth.len())
        .map(|i| geom.cell(i))
        .filter(|&c| truth.is_free(c) && keep(c))
        .min_by_key(|&c| c.dist2_cells(target))
        .expect("the urban map has free cells")
}

/// The planner's passability on a belief: believed free.
fn belief_free(belief: &BeliefGrid) -> impl Fn(usize) -> bool + '_ {
    let cells = belief.cells();
    move |i| cells[i] == Belief::Free
}

/// The belief of a robot that knows the west half of the map (columns `< width / 2`) exactly
/// and nothing of the east half.
fn west_half_known(truth: &TruthGrid) -> BeliefGrid {
    let geom = *truth.geometry();
    let half = geom.width() as i32 / 2;
    let cells = (0..truth.len())
        .map(|i| if geom.cell(i).x < half { Belief::from(truth.at(i)) } else { Belief::Unknown })
        .collect();
    Grid::from_cells(geom, cells).expect("same size as the truth")
}

fn bench_kernels(c: &mut Criterion) {
    let truth = generate_shipped("urban").expect("urban is a shipped map");
    let geom = *truth.geometry();
    let centre = Cell::new(geom.width() as i32 / 2, geom.height() as i32 / 2);
    let street = nearest_free(&truth, centre, |_| true);
    let mut fov = FovScratch::new();

    let empty = BeliefGrid::unknown(geom);
    // Sixteen more sensing positions, the street cells nearest to a 4 x 4 lattice over the
    // map, so that one figure does not hang on one street's view.
    let spread: Vec<Cell> = (0..16)
        .map(|k| {
            let x = (geom.width() as i32 * (2 * (k % 4) + 1)) / 8;
            let y = (geom.height() as i32 * (2 * (k / 4) + 1)) / 8;
            nearest_free(&truth, Cell::new(x, y), |_| true)
        })
        .collect();
    let n_spread: usize = spread
        .iter()
        .map(|&p| sense(&truth, &mut empty.clone(), p, LIDAR_RANGE_CELLS, &mut fov, |_, _| ()))
        .sum();
    let mut known_here = empty.clone();
    let n_visible = sense(&truth, &mut known_here, street, LIDAR_RANGE_CELLS, &mut fov, |_, _| ());

    // Gain points: the free cells of the known half nearest to 16 points on the boundary
    // column, i.e. frontier-like cells where a planner would ask for a gain.
    let half_known = west_half_known(&truth);
    let half = geom.width() as i32 / 2;
    let gain_points: Vec<Cell> = (0..16)
        .map(|k| {
            let y = (geom.height() as i32 * (2 * k + 1)) / 32;
            nearest_free(&truth, Cell::new(half - 1, y), |c| c.x < half)
        })
        .collect();
    let total_gain: u32 = gain_points
        .iter()
        .map(|&p| information_gain(&half_known, p, GAIN_RANGE_CELLS, &mut fov))
        .sum();

    let free = |i: usize| truth.cells()[i] == mace_core::grid::Truth::Free;
    let mut field = DistanceField::new(&geom);
    field.compute(free, &[street], None);
    let n_reached = field.reached().count();
    eprintln!(
        "kernels bench: urban {}x{}, street cell ({}, {}), {n_visible} cells visible at \
         {LIDAR_RANGE_CELLS} m ({n_spread} from the 16 spread positions), gain {total_gain} \
         over {} points at {GAIN_RANGE_CELLS} m, \
         {n_reached} cells in the distance field",
        geom.width(),
        geom.height(),
        street.x,
        street.y,
        gain_points.len(),
    );

    // The update: a field over the believed-free cells of the half-known belief, from a
    // street in the known half; then a scan from the boundary point that sees farthest into
    // the unknown half (ties: the northernmost) reveals cells there. The scan's journal,
    // free and occupied cells alike, is what the update is given, as in the simulation.
    let field_source = nearest_free(&truth, Cell::new(half / 2, centre.y), |c| c.x < half);
    let mut half_field = DistanceField::new(&geom);
    half_field.compute(belief_free(&half_known), &[field_source], None);
    let reveal = |p: Cell, fov: &mut FovScratch| {
        let mut revealed = half_known.clone();
        let mut journal: Vec<u32> = Vec::new();
        sense(&truth, &mut revealed, p, LIDAR_RANGE_CELLS, fov, |i, _| journal.push(i as u32));
        (revealed, journal)
    };
    let scan_at = *gain_points
        .iter()
        .max_by_key(|&&p| (reveal(p, &mut fov).1.len(), std::cmp::Reverse(p.y)))
        .expect("16 gain points");
    let (revealed, journal) = reveal(scan_at, &mut fov);
    let mut updated = half_field.clone();
    updated.add_passable(belief_free(&revealed), &journal);
    let changed = (0..geom.len()).filter(|&i| updated.units(i) != half_field.units(i)).count();
    eprintln!(
        "kernels bench: update after a scan from ({}, {}) revealing {} cells: {} of {} field \
         cells change",
        scan_at.x,
        scan_at.y,
        journal.len(),
        changed,
        updated.reached().count(),
    );

    let mut group = c.benchmark_group("kernels");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));

    group.bench_function("sense_200m_empty_belief", |b| {
        b.iter_batched_ref(
            || empty.clone(),
            |belief| {
                sense(&truth, belief, black_box(street), LIDAR_RANGE_CELLS, &mut fov, |_, _| ())
            },
            BatchSize::LargeInput,
        )
    });
    group.bench_function("sense_200m_empty_belief_x16", |b| {
        b.iter_batched_ref(
            || empty.clone(),
            |belief| {
                for &p in &spread {
                    sense(&truth, belief, black_box(p), LIDAR_RANGE_CELLS, &mut fov, |_, _| ());
                }
            },
            BatchSize::LargeInput,
        )
    });
    group.bench_function("sense_200m_known_surroundings", |b| {
        b.iter(|| {
            sense(
                &truth,
                &mut known_here,
                black_box(street),
                LIDAR_RANGE_CELLS,
                &mut fov,
                |_, _| (),
            )
        })
    });
    // On bit planes, as a trial senses: the truth's occupied cells and the cells the
    // belief may not know yet.
    let truth_bits = TruthBits::new(&truth);
    let all_unknown = UnknownBits::all(&geom);
    group.bench_function("sense_bits_200m_empty_belief", |b| {
        b.iter_batched_ref(
            || empty.clone(),
            |belief| {
                sense_bits(
                    &truth,
                    &truth_bits,
                    belief,
                    &all_unknown,
                    black_box(street),
                    LIDAR_RANGE_CELLS,
                    &mut fov,
                    |_, _| (),
                )
            },
            BatchSize::LargeInput,
        )
    });
    let mut known_bits = UnknownBits::all(&geom);
    for i in (0..known_here.len()).filter(|&i| known_here.at(i) != Belief::Unknown) {
        known_bits.known(i);
    }
    group.bench_function("sense_bits_200m_known_surroundings", |b| {
        b.iter(|| {
            sense_bits(
                &truth,
                &truth_bits,
                &mut known_here,
                &known_bits,
                black_box(street),
                LIDAR_RANGE_CELLS,
                &mut fov,
                |_, _| (),
            )
        })
    });
    group.bench_function("information_gain_60m_half_known_x16", |b| {
        b.iter(|| {
            gain_points
                .iter()
                .map(|&p| information_gain(&half_known, black_box(p), GAIN_RANGE_CELLS, &mut fov))
                .sum::<u32>()
        })
    });
    // The same gains from the belief's bit planes (what the gain cache ray-casts on a miss):
    // the same scan, whole stretches of a row at a time.
    let half_bits = BeliefBits::from_belief(&half_known);
    assert_eq!(
        gain_points
            .iter()
            .map(|&p| half_bits.information_gain(p, GAIN_RANGE_CELLS, &mut fov))
            .sum::<u32>(),
        total_gain
    );
    group.bench_function("information_gain_bits_60m_half_known_x16", |b| {
        b.iter(|| {
            gain_points
                .iter()
                .map(|&p| half_bits.information_gain(black_box(p), GAIN_RANGE_CELLS, &mut fov))
                .sum::<u32>()
        })
    });
    group.bench_function("distance_field_compute_all_free", |b| {
        b.iter(|| field.compute(free, black_box(&[street]), None))
    });
    let mut exact = PathScratch::new(&geom);
    group.bench_function("paths_dijkstra_all_free", |b| {
        b.iter(|| dijkstra(&geom, free, black_box(street), None, &mut exact))
    });
    group.bench_function("distance_field_add_passable_after_scan", |b| {
        b.iter_batched_ref(
            || half_field.clone(),
            |f| f.add_passable(belief_free(&revealed), black_box(&journal)),
            BatchSize::LargeInput,
        )
    });
    group.bench_function("distance_field_recompute_after_scan", |b| {
        b.iter(|| field.compute(belief_free(&revealed), black_box(&[field_source]), None))
    });
    group.finish();
}

criterion_group!(benches, bench_kernels);
criterion_main!(benches);
