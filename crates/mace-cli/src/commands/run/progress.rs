//! What `mace run` shows while trials run, and what an interruption reports.
//!
//! **Progress.** On a terminal, a bar that ticks from the first second: trials done, the step
//! ("st") and shared coverage of every running trial, and an ETA from the steps simulated so far
//! against the steps still expected (the mean finish step of the map's finished trials, or
//! before the first one ends, the running trials' steps extrapolated by their coverage).
//! Each running trial reports through a [`TickObserver`], which only stores two atomics per
//! step (no lock, no allocation); a watcher thread reads them ten times a second. Off a
//! terminal (logs, CI, cluster jobs) the output stays one line per finished trial.
//!
//! **Interruption.** Ctrl-C (or SIGTERM, as `scancel` sends) waits for a trial being
//! appended to `summary.csv` to be written, removes the partial logs of the running
//! trials, says how many trials the directory keeps and the exact `--resume` command, and
//! exits with status 130. Trials that were running are simply missing from the CSVs, so
//! `--resume` runs them again.

use super::csv_out::TrialRecord;
use super::{RunPlan, shell_quote};
use indicatif::{ProgressBar, ProgressStyle};
use mace_sim::{Event, StepObserver, StepState, TrialResult, TrialSpec};
use std::io::{IsTerminal as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Status of the exit after an interruption (128 + SIGINT), as shells report Ctrl-C.
pub const EXIT_INTERRUPTED: i32 = 130;

/// How often the watcher redraws the bar and looks for an interruption.
const WATCH_EVERY: Duration = Duration::from_millis(100);

/// What one worker's running trial has reached.
#[derive(Debug, Default)]
pub struct Slot {
    /// Index of the trial in the run's to-do list plus one; 0 when idle.
    trial: AtomicUsize,
    /// Its last step.
    step: AtomicU64,
    /// Its shared coverage, in 1/10000.
    coverage: AtomicU32,
}

/// Wraps a trial's observer and publishes its step and coverage to a [`Slot`].
#[derive(Debug)]
pub struct TickObserver<'a, O> {
    slot: Option<&'a Slot>,
    inner: &'a mut O,
}

impl<'a, O: StepObserver> TickObserver<'a, O> {
    /// Forwards to `inner`, publishing to `slot` (nothing when `None`).
    pub fn new(slot: Option<&'a Slot>, inner: &'a mut O) -> Self {
        Self { slot, inner }
    }
}

impl<O: StepObserver> StepObserver for TickObserver<'_, O> {
    fn on_start(&mut self, trial: &StepState<'_>) {
        self.inner.on_start(trial);
    }

    fn on_step(&mut self, trial: &StepState<'_>, events: &[Event]) {
        if let Some(slot) = self.slot {
            slot.step.store(trial.step_count(), Ordering::Relaxed);
            let cov = (trial.coverage().shared() * 10_000.0).round() as u32;
            slot.coverage.store(cov, Ordering::Relaxed);
        }
        self.inner.on_step(trial, events);
    }

    fn on_finish(&mut self, trial: &StepState<'_>, result: &TrialResult) {
        self.inner.on_finish(trial, result);
    }
}

/// Sets its flag when dropped: tells [`Progress::watch`] to stop.
#[derive(Debug)]
pub struct StopOnDrop<'a>(pub &'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// Per map: trials to run and what the finished ones took.
#[derive(Debug, Default)]
struct MapTally {
    trials: usize,
    coverage_target: f64,
    finished: AtomicUsize,
    finished_steps: AtomicU64,
}

/// The progress of one `mace run`.
#[derive(Debug)]
pub struct Progress {
    bar: Option<ProgressBar>,
    /// Per trial of the to-do list: its label and map.
    labels: Vec<String>,
    map_of: Vec<usize>,
    maps: Vec<MapTally>,
    /// One per worker thread.
    slots: Vec<Slot>,
    done: AtomicUsize,
    started: Instant,
}

impl Progress {
    /// Progress of `todo` (trials of `plan`) on `threads` workers; a bar only when stderr is
    /// a terminal.
    pub fn new(plan: &RunPlan, todo: &[TrialSpec], threads: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(todo.len() as u64 * 1000);
            if let Ok(style) =
                ProgressStyle::with_template("{elapsed_precise} [{bar:20}] {wide_msg}")
            {
                bar.set_style(style.progress_chars("=> "));
            }
            bar.enable_steady_tick(Duration::from_millis(250));
            bar
        });
        let mut maps: Vec<MapTally> = plan
            .maps
            .iter()
            .map(|m| MapTally {
                coverage_target: m.entry.config.coverage_target,
                ..Default::default()
            })
            .collect();
        for spec in todo {
            maps[spec.map].trials += 1;
        }
        Self {
            bar,
            labels: todo
                .iter()
                .map(|s| {
                    let key = plan.key(s);
                    format!("{} {} {}", key.map, key.strategy, key.seed)
                })
                .collect(),
            map_of: todo.iter().map(|s| s.map).collect(),
            maps,
            slots: (0..threads.max(1)).map(|_| Slot::default()).collect(),
            done: AtomicUsize::new(0),
            started: Instant::now(),
        }
    }

    /// Marks trial `k` of the to-do list as running on this worker and returns its slot
    /// (`None` outside the run's thread pool).
    pub fn begin(&self, k: usize) -> Option<&Slot> {
        let slot = self.slots.get(rayon::current_thread_index()?)?;
        slot.step.store(0, Ordering::Relaxed);
        slot.coverage.store(0, Ordering::Relaxed);
        slot.trial.store(k + 1, Ordering::Release);
        Some(slot)
    }

    /// Trial `k` ended with `record` (and is in `summary.csv`).
    pub fn trial_done(&self, k: usize, slot: Option<&Slot>, record: &TrialRecord) {
        if let Some(slot) = slot {
            slot.trial.store(0, Ordering::Release);
        }
        let tally = &self.maps[self.map_of[k]];
        tally.finished_steps.fetch_add(record.row.steps, Ordering::Relaxed);
        tally.finished.fetch_add(1, Ordering::Release);
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.bar.is_none() {
            let row = &record.row;
            let what = if row.finished {
                format!("finished at step {}", row.steps)
            } else {
                format!("unfinished after {}", crate::commands::plural(row.steps as usize, "step"))
            };
            // A closed stderr (`mace run … 2>&1 | head`) must not stop the run.
            let _ = writeln!(
                std::io::stderr(),
                "[{n}/{}] {}: {what}, shared coverage {:.3}, {:.1} s",
                self.labels.len(),
                row.key,
                row.shared_coverage,
                row.wall_s
            );
        }
    }

    /// Redraws the bar until `stop`, and handles an interruption when one comes: `partial`
    /// names the partial log of trial `k` of the to-do list, if it writes one.
    pub fn watch(&self, stop: &AtomicBool, partial: impl Fn(usize) -> Option<PathBuf>) {
        interrupt::WATCHED.store(true, Ordering::SeqCst);
        loop {
            if interrupt::REQUESTED.load(Ordering::SeqCst) {
                self.exit_interrupted(&partial);
            }
            if stop.load(Ordering::Acquire) {
                break;
            }
            self.refresh();
            std::thread::sleep(WATCH_EVERY);
        }
        interrupt::WATCHED.store(false, Ordering::SeqCst);
        // A signal that came in as the watch ended: nobody else would see it.
        if interrupt::REQUESTED.load(Ordering::SeqCst) {
            self.exit_interrupted(&partial);
        }
    }

    fn exit_interrupted(&self, partial: &impl Fn(usize) -> Option<PathBuf>) -> ! {
        interrupt::exit(self.bar.as_ref(), || {
            let running: Vec<usize> = self
                .slots
                .iter()
                .filter_map(|s| s.trial.load(Ordering::Acquire).checked_sub(1))
                .collect();
            let logs = running.iter().filter_map(|&k| partial(k)).collect();
            (running.len(), logs)
        })
    }

    /// The bar's position and message from the slots and tallies.
    fn refresh(&self) {
        let Some(bar) = &self.bar else { return };
        let running: Vec<(usize, u64, f64)> = self
            .slots
            .iter()
            .filter_map(|s| {
                let k = s.trial.load(Ordering::Acquire).checked_sub(1)?;
                let cov = f64::from(s.coverage.load(Ordering::Relaxed)) / 10_000.0;
                Some((k, s.step.load(Ordering::Relaxed), cov))
            })
            .collect();
        let tallies: Vec<MapSoFar> = self
            .maps
            .iter()
            .map(|m| MapSoFar {
                trials: m.trials,
                finished: m.finished.load(Ordering::Acquire),
                finished_steps: m.finished_steps.load(Ordering::Relaxed),
                coverage_target: m.coverage_target,
            })
            .collect();
        let now: Vec<RunningTrial> = running
            .iter()
            .map(|&(k, step, coverage)| RunningTrial { map: self.map_of[k], step, coverage })
            .collect();
        let estimate = estimate(&tallies, &now);
        let done = self.done.load(Ordering::Relaxed);
        bar.set_position((estimate.trials_done * 1000.0) as u64);
        let secs = self.started.elapsed().as_secs_f64();
        let eta = match estimate.remaining_steps {
            Some(rest) if estimate.steps_done > 0 && secs > 0.5 => {
                let rate = estimate.steps_done as f64 / secs;
                format!("ETA {}", short_duration(rest / rate))
            }
            _ => "ETA soon".to_string(),
        };
        let mut msg = format!("{done}/{} trials, {eta}", self.labels.len());
        for &(k, step, coverage) in &running {
            msg.push_str(&format!(" · {}: {step} st {:.0}%", self.labels[k], coverage * 100.0));
        }
        bar.set_message(msg);
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// `secs` as `45s`, `3m 10s` or `2h 05m`.
fn short_duration(secs: f64) -> String {
    let s = secs.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m {:02}s", s / 60, s % 60),
        _ => format!("{}h {:02}m", s / 3600, s % 3600 / 60),
    }
}

/// A map's tally at one moment.
#[derive(Debug, Clone, Copy)]
struct MapSoFar {
    trials: usize,
    finished: usize,
    finished_steps: u64,
    coverage_target: f64,
}

/// A running trial at one moment.
#[derive(Debug, Clone, Copy)]
struct RunningTrial {
    map: usize,
    step: u64,
    coverage: f64,
}

/// What the tallies say about the whole run.
#[derive(Debug, Clone, PartialEq)]
struct Estimate {
    /// Steps simulated so far (finished trials and running ones).
    steps_done: u64,
    /// Steps still to simulate, when every map has an estimate of a trial's length.
    remaining_steps: Option<f64>,
    /// Finished trials plus the estimated fraction of each running one.
    trials_done: f64,
}

/// Below this shared coverage a running trial is too young to extrapolate from.
const MIN_COVERAGE_TO_EXTRAPOLATE: f64 = 0.02;

/// The steps one trial of a map is expected to take: the mean of its finished trials, or
/// the running trials' steps scaled by how far their coverage is from the target.
fn expected_steps(map: usize, tally: &MapSoFar, running: &[RunningTrial]) -> Option<f64> {
    if tally.finished > 0 {
        return Some(tally.finished_steps as f64 / tally.finished as f64);
    }
    let guesses: Vec<f64> = running
        .iter()
        .filter(|r| r.map == map && r.coverage >= MIN_COVERAGE_TO_EXTRAPOLATE)
        .map(|r| r.step as f64 * tally.coverage_target / r.coverage)
        .collect();
    (!guesses.is_empty()).then(|| guesses.iter().sum::<f64>() / guesses.len() as f64)
}

fn estimate(maps: &[MapSoFar], running: &[RunningTrial]) -> Estimate {
    let mut steps_done: u64 = maps.iter().map(|m| m.finished_steps).sum();
    let mut remaining = Some(0.0);
    let mut trials_done: f64 = maps.iter().map(|m| m.finished as f64).sum();
    for (k, tally) in maps.iter().enumerate() {
        let here: Vec<&RunningTrial> = running.iter().filter(|r| r.map == k).collect();
        let queued = tally.trials.saturating_sub(tally.finished + here.len());
        let expected = expected_steps(k, tally, running);
        for r in &here {
            steps_done += r.step;
            if let Some(e) = expected {
                trials_done += (r.step as f64 / e.max(1.0)).min(0.99);
            }
        }
        remaining = match (remaining, expected) {
            (Some(sum), Some(e)) => Some(
                sum + here.iter().map(|r| (e - r.step as f64).max(0.0)).sum::<f64>()
                    + queued as f64 * e,
            ),
            (sum, _) if queued == 0 && here.is_empty() => sum,
            _ => None,
        };
    }
    Estimate { steps_done, remaining_steps: remaining, trials_done }
}

/// Ctrl-C and SIGTERM: a flag the watcher polls while trials run, and the note of what the
/// run directory keeps.
pub mod interrupt {
    use super::*;

    /// Set by the signal handler.
    pub(super) static REQUESTED: AtomicBool = AtomicBool::new(false);
    /// Whether a watcher polls [`REQUESTED`]; without one the handler exits itself.
    pub(super) static WATCHED: AtomicBool = AtomicBool::new(false);
    static EXITING: AtomicBool = AtomicBool::new(false);
    /// The run directory, its trial count and how many of them `summary.csv` holds. Held
    /// while a trial is appended, so an interruption never reports a half-written one.
    static NOTE: Mutex<Option<Note>> = Mutex::new(None);

    #[derive(Debug)]
    struct Note {
        dir: PathBuf,
        total: usize,
        kept: usize,
    }

    /// Installs the handler (once per process; later calls do nothing).
    pub fn install() {
        let _ = ctrlc::set_handler(|| {
            REQUESTED.store(true, Ordering::SeqCst);
            if !WATCHED.load(Ordering::SeqCst) {
                exit(None, || (0, Vec::new()));
            }
        });
    }

    /// From now on an interruption reports `dir`, which holds `kept` of `total` trials.
    pub fn note(dir: &Path, total: usize, kept: usize) {
        *lock() = Some(Note { dir: dir.to_path_buf(), total, kept });
    }

    /// Forgets the note (the run is complete).
    pub fn clear() {
        *lock() = None;
    }

    /// Runs `append` (writing one trial to `summary.csv`) so that an interruption waits
    /// for it, and counts the trial as kept when it succeeds.
    ///
    /// # Errors
    /// Whatever `append` returns.
    pub fn recording<R>(append: impl FnOnce() -> anyhow::Result<R>) -> anyhow::Result<R> {
        let mut note = lock();
        let r = append()?;
        if let Some(n) = note.as_mut() {
            n.kept += 1;
        }
        Ok(r)
    }

    fn lock() -> std::sync::MutexGuard<'static, Option<Note>> {
        NOTE.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The report of an interruption of the run in `dir` that keeps `kept` of `total`
    /// trials, `running` of them cut off.
    pub(super) fn message(dir: &Path, total: usize, kept: usize, running: usize) -> String {
        let cut = match running {
            0 => String::new(),
            1 => "; the trial that was running is not kept".to_string(),
            n => format!("; the {n} trials that were running are not kept"),
        };
        format!(
            "interrupted: {} keeps {kept} of {} in {}{cut}. Finish the run with: mace run \
             --resume --out {}",
            super::super::csv_out::SUMMARY_FILE,
            crate::commands::plural(total, "trial"),
            dir.display(),
            shell_quote(&dir.to_string_lossy())
        )
    }

    /// Reports the interruption and exits with [`EXIT_INTERRUPTED`]: waits for an append
    /// in flight, then asks `running` for the number of trials still running and their
    /// partial logs, clears `bar` and removes the logs.
    pub(super) fn exit(
        bar: Option<&ProgressBar>,
        running: impl FnOnce() -> (usize, Vec<PathBuf>),
    ) -> ! {
        if EXITING.swap(true, Ordering::SeqCst) {
            // The other thread that saw the signal is exiting.
            loop {
                std::thread::park();
            }
        }
        let note = lock();
        let (cut, partial) = running();
        if let Some(bar) = bar {
            bar.finish_and_clear();
        }
        for p in &partial {
            let _ = std::fs::remove_file(p);
        }
        let text = match note.as_ref() {
            Some(n) => message(&n.dir, n.total, n.kept, cut),
            None => "interrupted".to_string(),
        };
        let _ = writeln!(std::io::stderr(), "{text}");
        std::process::exit(EXIT_INTERRUPTED)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tally(trials: usize, finished: usize, finished_steps: u64) -> MapSoFar {
        MapSoFar { trials, finished, finished_steps, coverage_target: 0.99 }
    }

    #[test]
    fn the_estimate_uses_finished_trials_then_coverage() {
        // Nothing known yet: no ETA.
        let e = estimate(&[tally(4, 0, 0)], &[RunningTrial { map: 0, step: 10, coverage: 0.01 }]);
        assert_eq!((e.steps_done, e.remaining_steps), (10, None));
        // Extrapolated from a running trial at 33 % after 100 steps: 300 steps a trial.
        let r = [RunningTrial { map: 0, step: 100, coverage: 0.33 }];
        let e = estimate(&[tally(4, 0, 0)], &r);
        let rest = e.remaining_steps.unwrap();
        assert!((rest - (200.0 + 3.0 * 300.0)).abs() < 1e-6, "{rest}");
        // Two finished at 400 and 600 steps: 500 a trial; one running at 100.
        let r = [RunningTrial { map: 0, step: 100, coverage: 0.2 }];
        let e = estimate(&[tally(4, 2, 1000)], &r);
        assert_eq!(e.steps_done, 1100);
        assert_eq!(e.remaining_steps, Some(400.0 + 500.0));
        assert!((e.trials_done - 2.2).abs() < 1e-9);
        // A finished map and one with no information: no ETA; a finished map alone: 0.
        let e = estimate(&[tally(2, 2, 10), tally(1, 0, 0)], &[]);
        assert_eq!(e.remaining_steps, None);
        assert_eq!(estimate(&[tally(2, 2, 10)], &[]).remaining_steps, Some(0.0));
    }

    #[test]
    fn durations_are_short() {
        assert_eq!(short_duration(44.6), "45s");
        assert_eq!(short_duration(190.0), "3m 10s");
        assert_eq!(short_duration(7500.0), "2h 05m");
    }

    #[test]
    fn the_interruption_report_names_the_resume_command() {
        let msg = interrupt::message(Path::new("runs/my run"), 80, 12, 2);
        assert_eq!(
            msg,
            "interrupted: summary.csv keeps 12 of 80 trials in runs/my run; the 2 trials that \
             were running are not kept. Finish the run with: mace run --resume --out \
             'runs/my run'"
        );
        let msg = interrupt::message(Path::new("d"), 1, 0, 1);
        assert!(msg.contains("keeps 0 of 1 trial in d; the trial that was running"), "{msg}");
    }
}
