//! Per-step evidence of how a team spends the end of a trial: robots without a target,
//! new targets, targets taken over from a teammate, and the distance driven after the
//! team's global coverage first reaches 90 %. A measurement tool (nothing in the simulator
//! reads it); the numbers it prints are means over the seeds given.
//!
//! ```sh
//! cargo run --release -p mace-sim --example endgame -- \
//!     maps/tunnels_modified.map configs/tunnels_modified.yaml perfect-comm 0 20
//! # a map without a config: `-` for the config (the defaults scaled to its size); an
//! # optional last argument is YAML laid over the config, e.g.
//! #   'comm: {model: disk, range_m: 100000}'
//! ```
//!
//! Columns: `steps` (finish step), `last 10 %` (steps from 90 % global coverage to the
//! end), `idle` (robot-steps with neither a target nor a wait, per robot-step: a done robot
//! or one that found nothing to do), `new targets` (a robot taking a target other than the
//! one it held the step before, per robot-step), `taken over` (per trial: a new target that
//! a teammate held the step before), `distance` (metres, the team's total) and `distance
//! after 90 %`.

use mace_core::Cell;
use mace_sim::{SimConfig, StepObserver, StepState, Strategy, Trial};
use rayon::prelude::*;

/// What one trial did.
#[derive(Debug, Default, Clone, Copy)]
struct Probe {
    steps: u64,
    step90: Option<u64>,
    robot_steps: u64,
    idle: u64,
    new_targets: u64,
    taken_over: u64,
    distance_m: f64,
    distance_at90_m: f64,
}

/// The observer: the previous step's targets, and the counts.
struct Watch {
    prev: Vec<Option<Cell>>,
    probe: Probe,
}

impl StepObserver for Watch {
    fn on_step(&mut self, trial: &StepState<'_>, _events: &[mace_sim::Event]) {
        let robots = trial.robots();
        for r in robots {
            self.probe.robot_steps += 1;
            if r.target.is_none() && r.wait.is_none() {
                self.probe.idle += 1;
            }
            let now = r.target.map(|t| t.cell);
            if now.is_some() && now != self.prev[r.id] {
                self.probe.new_targets += 1;
                if self.prev.iter().enumerate().any(|(j, p)| j != r.id && *p == now) {
                    self.probe.taken_over += 1;
                }
            }
        }
        for r in robots {
            self.prev[r.id] = r.target.map(|t| t.cell);
        }
        if self.probe.step90.is_none() && trial.coverage().global() >= 0.9 {
            self.probe.step90 = Some(trial.step_count());
            self.probe.distance_at90_m = robots.iter().map(|r| r.stats.distance_m).sum();
        }
    }

    fn on_finish(&mut self, trial: &StepState<'_>, result: &mace_sim::TrialResult) {
        self.probe.steps = result.steps;
        self.probe.distance_m = trial.robots().iter().map(|r| r.stats.distance_m).sum();
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [map, config, strategy, from, to, rest @ ..] = args.as_slice() else {
        eprintln!(
            "usage: endgame MAP.map CONFIG.yaml|- STRATEGY FIRST_SEED END_SEED [OVERLAY_YAML]"
        );
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(map).expect("a readable .map file");
    let truth = mace_core::formats::movingai::parse(&text).expect("a MovingAI map");
    let geometry = *truth.geometry();
    let mut cfg = if config == "-" {
        SimConfig::scaled_for(geometry.extent_m(), geometry.resolution_m())
    } else {
        SimConfig::from_yaml(&std::fs::read_to_string(config).expect("a readable config"))
            .expect("a valid config")
    };
    if let Some(overlay) = rest.first() {
        cfg = cfg.overlaid_with(overlay).expect("a valid overlay");
    }
    let strategy = Strategy::by_name(strategy).expect("a registered strategy");
    let seeds: Vec<u64> = (from.parse().expect("a seed")..to.parse().expect("a seed")).collect();
    let component = mace_sim::metrics::largest_component(&truth);
    let probes: Vec<Probe> = seeds
        .par_iter()
        .map(|&seed| {
            let start = mace_sim::trial::start_cell_in(&truth, &component, seed).expect("a start");
            let trial =
                Trial::new("map", &truth, start, &cfg, strategy, seed).expect("a valid trial");
            let mut watch = Watch { prev: vec![None; cfg.team_size], probe: Probe::default() };
            trial.run(&mut watch);
            watch.probe
        })
        .collect();
    let n = probes.len() as f64;
    let mean = |f: &dyn Fn(&Probe) -> f64| probes.iter().map(f).sum::<f64>() / n;
    println!(
        "| condition | seeds | steps | last 10 % | idle | new targets | taken over | distance | distance after 90 % |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    println!(
        "| {} {} | {}–{} | {:.0} | {:.0} | {:.4} | {:.4} | {:.1} | {:.0} m | {:.0} m |",
        strategy.name(),
        rest.first().map_or("", String::as_str),
        seeds.first().copied().unwrap_or(0),
        seeds.last().copied().unwrap_or(0),
        mean(&|p| p.steps as f64),
        mean(&|p| p.steps.saturating_sub(p.step90.unwrap_or(p.steps)) as f64),
        mean(&|p| p.idle as f64 / p.robot_steps.max(1) as f64),
        mean(&|p| p.new_targets as f64 / p.robot_steps.max(1) as f64),
        mean(&|p| p.taken_over as f64),
        mean(&|p| p.distance_m),
        mean(&|p| p.distance_m - if p.step90.is_some() { p.distance_at90_m } else { p.distance_m }),
    );
}
