//! What one configuration did over its seeds ([`Row`]) and the selection rule ([`choose`]).
//!
//! **Rule.** Among the rows of one stage, the *active* ones — on average at least one window
//! attended per robot per trial, i.e. `windows_attended` summed over the trials ≥ team size ×
//! trials — the one with the lowest mean finish step of the tuned strategy (unfinished
//! trials count with their step count, `max_steps`, as everywhere in `mace run`). **Ties**
//! (equal means: equal step sums, as every row of a stage has the same seeds) go to the
//! smaller `Δc`, then the smaller `δ`, then the smaller `missed_limit`: the configuration
//! that schedules more often and looks ahead less. **No active row**: nothing is chosen
//! ([`Choice::NoneActive`], naming the lowest-mean row for the report); a configuration in
//! which the strategy never goes to a window is its Opportunistic baseline under another
//! name, so picking it would report a tuned strategy that does not schedule anything.

use super::grid::Point;
use mace_sim::Strategy;

/// One trial's outcome, as much of it as the tuning needs (a row of `trials.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    /// Whether the team reached the coverage target.
    pub finished: bool,
    /// Steps taken (the finish step when finished).
    pub steps: u64,
    /// Windows scheduled (pairs).
    pub windows_scheduled: u64,
    /// Windows attended (robots).
    pub windows_attended: u64,
    /// Windows in which the pair communicated.
    pub windows_successful: u64,
    /// Mandatory rendezvous.
    pub forced_rendezvous: u64,
}

/// One configuration of one stage over its seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The map.
    pub map: String,
    /// The tuned strategy.
    pub strategy: Strategy,
    /// 1 or 2.
    pub stage: u8,
    /// First seed.
    pub seed_base: u64,
    /// Number of seeds (= trials).
    pub seeds: u64,
    /// The configuration.
    pub point: Point,
    /// Robots per team (the active threshold).
    pub team_size: usize,
    /// Trials that reached the coverage target.
    pub finished: u64,
    /// Sum of the trials' steps.
    pub steps_sum: u64,
    /// Sums of the window counters.
    pub scheduled_sum: u64,
    /// Sum of `windows_attended`.
    pub attended_sum: u64,
    /// Sum of `windows_successful`.
    pub successful_sum: u64,
    /// Sum of `forced_rendezvous`.
    pub forced_sum: u64,
    /// Opportunistic's mean finish step on the same seeds, when the reference was run.
    pub opportunistic_mean: Option<f64>,
}

impl Row {
    /// The row of `outcomes` (one per seed).
    #[allow(clippy::too_many_arguments)]
    pub fn from_outcomes(
        map: &str,
        strategy: Strategy,
        stage: u8,
        seed_base: u64,
        point: Point,
        team_size: usize,
        outcomes: &[Outcome],
        opportunistic_mean: Option<f64>,
    ) -> Row {
        let sum = |f: fn(&Outcome) -> u64| outcomes.iter().map(f).sum::<u64>();
        Row {
            map: map.to_string(),
            strategy,
            stage,
            seed_base,
            seeds: outcomes.len() as u64,
            point,
            team_size,
            finished: outcomes.iter().filter(|o| o.finished).count() as u64,
            steps_sum: sum(|o| o.steps),
            scheduled_sum: sum(|o| o.windows_scheduled),
            attended_sum: sum(|o| o.windows_attended),
            successful_sum: sum(|o| o.windows_successful),
            forced_sum: sum(|o| o.forced_rendezvous),
            opportunistic_mean,
        }
    }

    fn per_trial(&self, sum: u64) -> f64 {
        if self.seeds == 0 { f64::NAN } else { sum as f64 / self.seeds as f64 }
    }

    /// Mean finish step.
    pub fn mean_finish(&self) -> f64 {
        self.per_trial(self.steps_sum)
    }

    /// Windows attended per trial.
    pub fn attended_per_trial(&self) -> f64 {
        self.per_trial(self.attended_sum)
    }

    /// Successful windows per trial.
    pub fn successful_per_trial(&self) -> f64 {
        self.per_trial(self.successful_sum)
    }

    /// Scheduled windows per trial.
    pub fn scheduled_per_trial(&self) -> f64 {
        self.per_trial(self.scheduled_sum)
    }

    /// Mandatory rendezvous per trial.
    pub fn forced_per_trial(&self) -> f64 {
        self.per_trial(self.forced_sum)
    }

    /// At least one window attended per robot per trial, on average (exact, on the sums).
    pub fn active(&self) -> bool {
        self.seeds > 0 && self.attended_sum >= self.team_size as u64 * self.seeds
    }

    /// Change of the mean finish against Opportunistic's, percent (negative = faster).
    pub fn vs_opportunistic_pct(&self) -> Option<f64> {
        let o = self.opportunistic_mean?;
        (o > 0.0).then(|| (self.mean_finish() - o) / o * 100.0)
    }

    /// The order of the rule: mean finish (the step sum, as a stage's rows share their
    /// seeds; the mean otherwise), then `Δc`, `δ`, `missed_limit`.
    fn rank(&self, other: &Row) -> std::cmp::Ordering {
        let by_mean = if self.seeds == other.seeds {
            self.steps_sum.cmp(&other.steps_sum)
        } else {
            self.mean_finish().total_cmp(&other.mean_finish())
        };
        by_mean
            .then(self.point.interval_steps.cmp(&other.point.interval_steps))
            .then(self.point.lookahead_steps.cmp(&other.point.lookahead_steps))
            .then(self.point.missed_limit.cmp(&other.point.missed_limit))
    }
}

/// What the rule made of one stage's rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// The index of the chosen row.
    Chosen(usize),
    /// No row was active; the index of the lowest-mean row (reported, not chosen), if any.
    NoneActive(Option<usize>),
}

impl Choice {
    /// The chosen row's index, if one was chosen.
    pub fn chosen(self) -> Option<usize> {
        match self {
            Choice::Chosen(k) => Some(k),
            Choice::NoneActive(_) => None,
        }
    }
}

/// Applies the rule to `rows` (one stage of one map and strategy).
pub fn choose(rows: &[Row]) -> Choice {
    let best = |active_only: bool| {
        rows.iter()
            .enumerate()
            .filter(|(_, r)| !active_only || r.active())
            .min_by(|(_, a), (_, b)| a.rank(b))
            .map(|(k, _)| k)
    };
    match best(true) {
        Some(k) => Choice::Chosen(k),
        None => Choice::NoneActive(best(false)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::tune::grid::Fraction;

    fn row(interval: u64, lookahead: u64, ml: u32, steps: &[u64], attended: &[u64]) -> Row {
        let outcomes: Vec<Outcome> = steps
            .iter()
            .zip(attended)
            .map(|(&steps, &windows_attended)| Outcome {
                finished: true,
                steps,
                windows_scheduled: 10,
                windows_attended,
                windows_successful: 1,
                forced_rendezvous: 0,
            })
            .collect();
        let point = Point {
            interval_steps: interval,
            lookahead_steps: lookahead,
            missed_limit: ml,
            fraction: Fraction::between(lookahead, interval),
        };
        Row::from_outcomes("m", Strategy::Mace, 2, 100, point, 3, &outcomes, Some(1000.0))
    }

    #[test]
    fn the_lowest_mean_among_active_rows_wins() {
        let rows = [
            row(450, 68, 2, &[900, 1100], &[3, 4]), // mean 1000, active (7 ≥ 6)
            row(600, 60, 4, &[800, 900], &[2, 3]),  // mean 850, inactive (5 < 6)
            row(300, 45, 2, &[950, 1000], &[9, 9]), // mean 975, active
            row(600, 90, 2, &[1200, 1200], &[6, 6]), // mean 1200, active
        ];
        assert!(rows[0].active() && !rows[1].active());
        assert_eq!(choose(&rows), Choice::Chosen(2));
        assert_eq!(rows[2].vs_opportunistic_pct(), Some(-2.5));
        assert_eq!(rows[2].attended_per_trial(), 9.0);
    }

    #[test]
    fn exactly_one_window_per_robot_is_active() {
        // 3 robots, 2 trials: 6 windows attended in all is the threshold.
        assert!(row(450, 68, 2, &[1, 1], &[2, 4]).active());
        assert!(!row(450, 68, 2, &[1, 1], &[2, 3]).active());
    }

    #[test]
    fn ties_go_to_the_smaller_interval_then_lookahead_then_limit() {
        let rows = [
            row(600, 60, 2, &[1000, 1000], &[9, 9]),
            row(450, 68, 4, &[900, 1100], &[9, 9]),
            row(450, 68, 2, &[1100, 900], &[9, 9]),
            row(450, 90, 2, &[1000, 1000], &[9, 9]),
        ];
        assert_eq!(choose(&rows), Choice::Chosen(2));
        // The order of the rows does not matter.
        let mut reversed = rows.to_vec();
        reversed.reverse();
        assert_eq!(choose(&reversed), Choice::Chosen(1));
    }

    #[test]
    fn nothing_is_chosen_when_no_row_is_active() {
        let rows = [row(600, 60, 4, &[900, 900], &[0, 1]), row(450, 68, 2, &[800, 950], &[2, 2])];
        assert_eq!(choose(&rows), Choice::NoneActive(Some(1)));
        assert_eq!(choose(&rows).chosen(), None);
        assert_eq!(choose(&[]), Choice::NoneActive(None));
    }
}
