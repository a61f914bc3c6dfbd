//! The MCAP trial log as a [`StepObserver`]: turns a running trial's [`StepState`] into
//! `TrialLog` calls — the true map at step 0, beliefs every [`BELIEF_EVERY_STEPS`] steps and for each member
//! of an exchange that changed a map (each only when that robot's belief changed since its
//! last belief message), and the scene, transforms, metrics and event lines every step (the
//! writer itself writes plans and corridors only when they change). Cells become metres
//! through `GridGeometry::cell_center_m`. It decides what a log holds at each [`LogDetail`],
//! not where logs go.
//!
//! The log is written to `<name>.mcap.part` and renamed to `<name>.mcap` only when complete,
//! so a `.mcap` file in a run directory is always a whole log.

use super::manifest::LogDetail;
use crate::mcap_log::{
    CorridorDraw, EventLevel, MetricsFrame, PlanDraw, RobotDraw, SceneFrame, TrialLog,
    TrialLogOptions,
};
use anyhow::Context as _;
use mace_core::{Cell, GridGeometry};
use mace_sim::{Event, StepObserver, StepState, TrialResult};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Every robot's belief is written at steps that are multiples of this (and at the end),
/// when it changed since its last belief message.
pub const BELIEF_EVERY_STEPS: u64 = 10;

/// Writes one trial's log; errors are kept and reported by [`McapObserver::finish`] (the
/// observer callbacks cannot fail, and a failed log must not stop the trial).
pub struct McapObserver {
    log: Option<TrialLog<BufWriter<File>>>,
    detail: LogDetail,
    part: PathBuf,
    path: PathBuf,
    error: Option<anyhow::Error>,
    /// Length of each robot's journal when its belief was last written: the journal grows
    /// exactly when the belief changes, so an equal length means an unchanged belief.
    belief_journal: Vec<Option<usize>>,
    robot_coverage: Vec<f64>,
    text: String,
}

impl std::fmt::Debug for McapObserver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapObserver")
            .field("path", &self.path)
            .field("detail", &self.detail)
            .finish_non_exhaustive()
    }
}

impl McapObserver {
    /// Starts the log that will end up at `path` (`.mcap`) for `robot_count` robots.
    /// `detail` must not be [`LogDetail::None`].
    ///
    /// # Errors
    /// When the file cannot be created; the error names it.
    pub fn create(
        path: &Path,
        robot_count: usize,
        geom: &GridGeometry,
        step_duration_s: f64,
        detail: LogDetail,
    ) -> anyhow::Result<Self> {
        let mut name = path.file_name().unwrap_or_default().to_os_string();
        name.push(".part");
        let part = path.with_file_name(name);
        let options = TrialLogOptions {
            step_duration_s,
            cell_size_m: geom.resolution_m(),
            ..TrialLogOptions::default()
        };
        let log = TrialLog::create(&part, robot_count, &options)?;
        Ok(Self {
            log: Some(log),
            detail,
            part,
            path: path.to_path_buf(),
            error: None,
            belief_journal: vec![None; robot_count],
            robot_coverage: Vec::with_capacity(robot_count),
            text: String::new(),
        })
    }

    /// Finishes the file and renames it into place.
    ///
    /// # Errors
    /// The first error any write hit, or a failure to finish or rename the file.
    pub fn finish(mut self) -> anyhow::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        let log = self.log.take().context("the log was already closed")?;
        log.finish()?;
        std::fs::rename(&self.part, &self.path).with_context(|| {
            format!("{}: cannot rename to {}", self.part.display(), self.path.display())
        })
    }

    /// Runs `write` on the log unless an earlier write failed; keeps the first error and
    /// stops logging after it.
    fn write(&mut self, write: impl FnOnce(&mut TrialLog<BufWriter<File>>) -> anyhow::Result<()>) {
        if let Some(log) = self.log.as_mut()
            && self.error.is_none()
            && let Err(e) = write(log)
        {
            self.error = Some(e);
        }
    }

    /// Writes the belief of every robot `k` with `which(k)`, unless it is unchanged since
    /// its last belief message (the viewer already shows it then).
    fn beliefs(&mut self, trial: &StepState<'_>, which: impl Fn(usize) -> bool) {
        if self.detail != LogDetail::Full {
            return;
        }
        let t = trial.step_count();
        for (k, r) in trial.robots().iter().enumerate() {
            let journal = Some(r.journal.len());
            if which(k) && self.belief_journal[k] != journal {
                self.write(|log| log.belief(t, k, &r.belief));
                self.belief_journal[k] = journal;
            }
        }
    }

    fn scene_and_metrics(&mut self, trial: &StepState<'_>) {
        let t = trial.step_count();
        let frame = scene_frame(trial, self.detail);
        let cov = trial.coverage();
        self.robot_coverage.clear();
        self.robot_coverage.extend((0..trial.robots().len()).map(|k| cov.robot(k)));
        let metrics = MetricsFrame {
            global_coverage: cov.global(),
            shared_coverage: cov.shared(),
            robot_coverage: &self.robot_coverage,
            links: frame.links.len(),
        };
        let result = self.log.as_mut().filter(|_| self.error.is_none()).map(|log| {
            log.scene(t, &frame)?;
            log.metrics(t, &metrics)
        });
        if let Some(Err(e)) = result {
            self.error = Some(e);
        }
    }
}

impl StepObserver for McapObserver {
    fn on_start(&mut self, trial: &StepState<'_>) {
        let start = trial.robots().first().map_or(Cell::new(0, 0), |r| r.pos);
        let meta = BTreeMap::from([
            ("map".to_owned(), trial.map_name().to_owned()),
            ("strategy".to_owned(), trial.strategy().name().to_owned()),
            ("seed".to_owned(), trial.seed().to_string()),
            ("start_cell".to_owned(), format!("{} {}", start.x, start.y)),
            ("team_size".to_owned(), trial.robots().len().to_string()),
            ("log".to_owned(), self.detail.name().to_owned()),
            ("config".to_owned(), trial.config().to_yaml()),
        ]);
        self.write(|log| log.metadata("trial", meta));
        if self.detail == LogDetail::Full {
            self.write(|log| log.truth(0, trial.truth()));
        }
        self.beliefs(trial, |_| true);
        self.scene_and_metrics(trial);
    }

    fn on_step(&mut self, trial: &StepState<'_>, events: &[Event]) {
        let t = trial.step_count();
        let geom = *trial.truth().geometry();
        for event in events {
            let Some(level) = describe(event, &geom, &mut self.text) else { continue };
            let text = std::mem::take(&mut self.text);
            self.write(|log| log.event(t, level, &text));
            self.text = text;
        }
        let mut changed = vec![false; trial.robots().len()];
        for event in events {
            if let Event::Exchange { members, changed: n } = event
                && *n > 0
            {
                for &m in members {
                    changed[m] = true;
                }
            }
        }
        let every = t.is_multiple_of(BELIEF_EVERY_STEPS);
        self.beliefs(trial, |k| every || changed[k]);
        self.scene_and_metrics(trial);
    }

    fn on_finish(&mut self, trial: &StepState<'_>, result: &TrialResult) {
        let t = trial.step_count();
        let text = if result.finished {
            format!("trial finished at step {t}: shared coverage {:.4}", result.shared_coverage)
        } else {
            format!(
                "trial stopped at max_steps {t}: shared coverage {:.4} below the target",
                result.shared_coverage
            )
        };
        // Every trial on a connected map must finish well before `max_steps` (SPEC §4): one
        // that did not has stalled, which is a fault worth the error level.
        let level = if result.finished { EventLevel::Info } else { EventLevel::Error };
        self.write(|log| log.event(t, level, &text));
        self.beliefs(trial, |_| true);
    }
}

/// Writes the `/events` line for `event` into `out`; `None` for events not worth a line
/// (exchanges that changed nothing happen every step two robots stay in contact).
fn describe(event: &Event, geom: &GridGeometry, out: &mut String) -> Option<EventLevel> {
    use std::fmt::Write as _;
    out.clear();
    let ids = |m: &[usize]| m.iter().map(usize::to_string).collect::<Vec<_>>().join(",");
    let level = match event {
        Event::LinkUp { a, b } => {
            let _ = write!(out, "link up {a}-{b}");
            EventLevel::Info
        }
        Event::LinkDown { a, b } => {
            let _ = write!(out, "link down {a}-{b}");
            EventLevel::Info
        }
        Event::Exchange { changed: 0, .. } => return None,
        Event::Exchange { members, changed } => {
            let _ = write!(out, "exchange {}: {changed} cells changed", ids(members));
            EventLevel::Info
        }
        Event::RegionsUpdated { members } => {
            let _ = write!(out, "regions updated by {}", ids(members));
            EventLevel::Info
        }
        Event::WindowScheduled { a, b, t_c, corridor_cells } => {
            let _ = write!(
                out,
                "window {a}-{b} scheduled at step {t_c} (corridor of {corridor_cells} cells)"
            );
            EventLevel::Info
        }
        Event::WindowSuccess { a, b } => {
            let _ = write!(out, "window {a}-{b} kept");
            EventLevel::Info
        }
        Event::WindowMissed { a, b, missed } => {
            let _ = write!(out, "window missed {a}-{b} (missed={missed})");
            EventLevel::Warning
        }
        Event::ForcedRendezvous { a, b } => {
            let _ = write!(out, "forced rendezvous {a}-{b}");
            EventLevel::Warning
        }
        Event::Detour { robot, teammate, length_cells, slack } => {
            let kind = if *slack { "slack route" } else { "detour" };
            let _ =
                write!(out, "robot {robot}: {kind} towards {teammate} ({length_cells:.1} cells)");
            EventLevel::Info
        }
        Event::Meeting { point, at } => {
            let [x, y] = geom.cell_center_m(*point);
            let _ = write!(
                out,
                "team meeting held; next at ({x:.1}, {y:.1}) m, cell ({}, {}), step {at}",
                point.x, point.y
            );
            EventLevel::Info
        }
        Event::RobotDone { robot } => {
            let _ = write!(out, "robot {robot} done: no reachable frontier");
            EventLevel::Info
        }
    };
    Some(level)
}

/// What the scene topics show at the trial's current step. [`LogDetail::Summary`] keeps
/// poses, waiting flags and links (so its logs have no plan or corridor topics);
/// [`LogDetail::Full`] adds paths, targets, frontiers, regions and MACE corridors.
pub fn scene_frame(trial: &StepState<'_>, detail: LogDetail) -> SceneFrame {
    let geom = trial.truth().geometry();
    let m = |c: Cell| geom.cell_center_m(c);
    let full = detail == LogDetail::Full;
    let robots = trial
        .robots()
        .iter()
        .map(|r| {
            let mut plan = PlanDraw::default();
            if full {
                // The whole path as planned, from where the robot stood when it planned,
                // not just the part still ahead: it then changes only when the robot
                // replans, so `/robot_<k>/plan` is rewritten that rarely (the robot's sphere on
                // `/scene` shows how far along it the robot is).
                if r.target.is_some() && r.path.len() > r.path_next {
                    plan.path_m = r.path.iter().map(|&c| m(c)).collect();
                }
                plan.target_m = r.target.map(|t| m(t.cell));
                plan.frontiers_m = r.last_frontiers.iter().map(|f| m(f.rep)).collect();
                plan.regions_m = r.last_regions.iter().map(|&c| m(c)).collect();
            }
            RobotDraw { id: r.id, pos_m: m(r.pos), waiting: r.wait.is_some(), plan }
        })
        .collect();
    let n = trial.robots().len();
    let links = trial.links();
    let links = (0..n)
        .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
        .filter(|&(a, b)| links.linked(a, b))
        .collect();
    let mut corridors = Vec::new();
    if full {
        // Only MACE-family strategies schedule corridors. Both robots of a pair hold the same
        // schedule; the lower id's copy is drawn.
        for a in 0..n {
            for b in a + 1..n {
                let corridor = &trial.robots()[a].windows[b].corridor;
                if !corridor.is_empty() {
                    corridors.push(CorridorDraw {
                        a,
                        b,
                        points_m: corridor.iter().map(|&c| m(c)).collect(),
                    });
                }
            }
        }
    }
    SceneFrame { robots, corridors, links }
}
