//! A seeded family of random VOP instances shaped like a MACE detour, shared by the quality
//! test (heuristic against [`super::solve_exact`]) and the criterion bench of the heuristic,
//! so both score the same problems.
//!
//! Each instance ([`random_instance`]) has, in a square of side [`SIDE`]:
//!
//! - node 0, the source (the robot), uniform in the square;
//! - nodes `1..=FRONTIERS`, the prized frontiers, uniform in the square, each with a prize
//!   uniform in `[PRIZE_MIN, PRIZE_MAX)` (the simulation's prizes are frontier utilities
//!   shifted to be positive; their scale does not matter to the solver, only their spread);
//! - the last [`SINKS`] nodes, the sinks (corridor points), uniform in the square;
//! - Euclidean distances, and a budget of the distance from the source to its nearest sink
//!   plus a detour allowance uniform in `[DETOUR_MIN, DETOUR_MAX)`.
//!
//! **Determinism.** Randomness comes from [`ChaCha8Rng`] seeded with the instance's seed,
//! and every real number is built from its raw 64-bit outputs (53 bits per draw), not through
//! `rand`'s distributions, so the same seed gives the same instance on every platform and
//! `rand` release.

use super::VopInstance;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// Prized frontiers per instance.
pub const FRONTIERS: usize = 14;
/// Sinks (corridor points) per instance.
pub const SINKS: usize = 3;
/// Side of the square every point lies in.
pub const SIDE: f64 = 100.0;
/// Smallest detour allowance on top of the distance to the nearest sink.
pub const DETOUR_MIN: f64 = 60.0;
/// Largest detour allowance (exclusive).
pub const DETOUR_MAX: f64 = 220.0;
/// Smallest frontier prize.
pub const PRIZE_MIN: f64 = 1.0;
/// Largest frontier prize (exclusive).
pub const PRIZE_MAX: f64 = 10.0;

/// Seeds of the scored set: the test and the bench use instances `0..SCORED_INSTANCES`.
pub const SCORED_INSTANCES: u64 = 40;

/// The instance of the family with this seed (layout and distributions in the module doc).
pub fn random_instance(seed: u64) -> VopInstance {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut unit = move || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    let n = 1 + FRONTIERS + SINKS;
    let mut points = Vec::with_capacity(n);
    let mut prizes = Vec::with_capacity(n);
    for node in 0..n {
        points.push([SIDE * unit(), SIDE * unit()]);
        let frontier = (1..=FRONTIERS).contains(&node);
        prizes.push(if frontier { PRIZE_MIN + (PRIZE_MAX - PRIZE_MIN) * unit() } else { 0.0 });
    }
    let sinks: Vec<usize> = (1 + FRONTIERS..n).collect();
    let nearest = sinks
        .iter()
        .map(|&s| (points[s][0] - points[0][0]).hypot(points[s][1] - points[0][1]))
        .fold(f64::INFINITY, f64::min);
    let budget = nearest + DETOUR_MIN + (DETOUR_MAX - DETOUR_MIN) * unit();
    // Finite points, prizes ≥ 1 only on frontiers, distinct source and sinks: always valid.
    VopInstance::from_coordinates(&points, 0, sinks, prizes, budget)
        .expect("the random family builds valid instances")
}

/// The scored set: instances `0..SCORED_INSTANCES`.
pub fn scored_instances() -> Vec<VopInstance> {
    (0..SCORED_INSTANCES).map(random_instance).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instances_have_the_documented_shape_and_are_reproducible() {
        for seed in 0..SCORED_INSTANCES {
            let inst = random_instance(seed);
            assert_eq!(inst, random_instance(seed), "seed {seed}");
            assert_eq!(inst.len(), 1 + FRONTIERS + SINKS);
            assert_eq!(inst.source(), 0);
            assert_eq!(inst.prize_nodes(), (1..=FRONTIERS).collect::<Vec<_>>());
            assert!(
                inst.prizes()[1..=FRONTIERS].iter().all(|p| (PRIZE_MIN..PRIZE_MAX).contains(p))
            );
            let nearest = inst.dist(0, inst.sinks_by_distance()[0]);
            let detour = inst.budget() - nearest;
            assert!((DETOUR_MIN - 1e-9..DETOUR_MAX + 1e-9).contains(&detour), "seed {seed}");
        }
        assert_ne!(random_instance(0), random_instance(1));
    }

    /// Pins the first draws, so a change in `rand_chacha`'s stream fails here rather than
    /// silently changing the scored set.
    #[test]
    fn first_instance_is_pinned() {
        let inst = random_instance(0);
        let budget = inst.budget();
        let prize = inst.prizes()[1];
        assert!((budget - PINNED_BUDGET).abs() < 1e-9, "budget {budget:?}");
        assert!((prize - PINNED_PRIZE).abs() < 1e-9, "prize {prize:?}");
    }

    const PINNED_BUDGET: f64 = 178.73812289908767;
    const PINNED_PRIZE: f64 = 8.911996461627567;
}
