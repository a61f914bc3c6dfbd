//! Batches of trials over maps × strategies × seeds, in parallel with rayon, with results in
//! a fixed order and identical on any thread count (each trial depends only on its map,
//! strategy, seed and config).

use crate::config::SimConfig;
use crate::metrics::largest_component;
use crate::result::TrialResult;
use crate::strategies::Strategy;
use crate::trial::{SimError, Trial, start_cell_in};
use mace_core::grid::TruthGrid;
use rayon::prelude::*;

/// One map of a batch with its config.
#[derive(Debug, Clone)]
pub struct BatchMap {
    /// Name used in results.
    pub name: String,
    /// The true map.
    pub truth: TruthGrid,
    /// Parameters for this map.
    pub config: SimConfig,
}

/// One trial of a batch: indices into the batch's maps, a strategy and a seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TrialSpec {
    /// Index of the map in the batch.
    pub map: usize,
    /// Strategy.
    pub strategy: Strategy,
    /// Seed.
    pub seed: u64,
}

/// Every trial of `maps × strategies × seeds`, in the canonical order (map, then seed, then
/// strategy in the order given).
pub fn trial_specs(n_maps: usize, strategies: &[Strategy], seeds: &[u64]) -> Vec<TrialSpec> {
    let mut specs = Vec::with_capacity(n_maps * strategies.len() * seeds.len());
    for map in 0..n_maps {
        for &seed in seeds {
            for &strategy in strategies {
                specs.push(TrialSpec { map, strategy, seed });
            }
        }
    }
    specs
}

/// Runs one trial of a batch without an observer.
pub fn run_spec(
    maps: &[BatchMap],
    components: &[Vec<u32>],
    spec: TrialSpec,
) -> Result<TrialResult, SimError> {
    let m = &maps[spec.map];
    let start =
        start_cell_in(&m.truth, &components[spec.map], spec.seed).ok_or(SimError::NoFreeCell)?;
    let trial = Trial::new(&m.name, &m.truth, start, &m.config, spec.strategy, spec.seed)?;
    Ok(trial.run(&mut ()))
}

/// The largest free component of each map (start cells are drawn from it); compute once
/// per batch.
pub fn components(maps: &[BatchMap]) -> Vec<Vec<u32>> {
    maps.iter().map(|m| largest_component(&m.truth)).collect()
}

/// Runs `specs` on the current rayon pool and returns the results in `specs` order.
/// `on_done` is called from worker threads as each trial finishes (in completion order),
/// e.g. to append a CSV row or advance a progress bar.
pub fn run_batch(
    maps: &[BatchMap],
    specs: &[TrialSpec],
    on_done: impl Fn(&TrialSpec, &Result<TrialResult, SimError>) + Sync,
) -> Vec<Result<TrialResult, SimError>> {
    let comps = components(maps);
    specs
        .par_iter()
        .with_max_len(1)
        .map(|spec| {
            let r = run_spec(maps, &comps, *spec);
            on_done(spec, &r);
            r
        })
        .collect()
}
