//! The per-trial CSV files of a run directory: `summary.csv` (one row per trial),
//! `progress.csv` (coverage every [`PROGRESS_EVERY_STEPS`] steps per trial) and, in runs with
//! a strategy that keeps window records, `windows.csv` (one row per MACE window or
//! Rendezvous meeting); their rows as plain structs, appending as trials end, reading back
//! for `--resume` and `mace merge`, and the final rewrite in canonical trial order. It does
//! not decide that order (the caller passes the trials sorted; a trial's windows come in
//! its own canonical order) nor compute statistics.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so a row read back and
//! written again is the same text: a resumed or merged run reproduces an uninterrupted run's
//! files byte for byte, except the two wall-clock columns (`planner_s`, `wall_s`), which no
//! two runs share.

use anyhow::{Context as _, bail};
use mace_core::Cell;
use mace_sim::{
    CommStats, RobotWindow, Strategy, TrialResult, WhyNot, WindowKind, WindowOutcome, WindowRecord,
};
use std::fs::{File, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// File name of the per-trial summary.
pub const SUMMARY_FILE: &str = "summary.csv";
/// File name of the coverage samples.
pub const PROGRESS_FILE: &str = "progress.csv";
/// File name of the window and meeting records.
pub const WINDOWS_FILE: &str = "windows.csv";
/// Coverage is sampled at every step that is a multiple of this, and at the final step.
pub const PROGRESS_EVERY_STEPS: u64 = 10;

/// Columns of `summary.csv`, in order.
pub const SUMMARY_HEADER: [&str; 27] = [
    "map",
    "strategy",
    "seed",
    "start_x",
    "start_y",
    "finished",
    "steps",
    "shared_coverage",
    "global_coverage",
    "team_size",
    "distance_m",
    "link_ups",
    "exchanges",
    "region_updates",
    "windows_scheduled",
    "windows_attended",
    "windows_successful",
    "windows_missed",
    "forced_rendezvous",
    "meetings",
    "comm_travel_steps",
    "wait_steps",
    "redundant_cells",
    "explore_steps",
    "explore_new_cells",
    "planner_s",
    "wall_s",
];

/// Columns of `windows.csv`, in order. Per-robot columns (from `dist_at_open_m` to
/// `travel_new_cells`) hold one value per robot of `robots`, `;`-separated.
pub const WINDOWS_HEADER: [&str; 20] = [
    "map",
    "strategy",
    "seed",
    "kind",
    "robots",
    "scheduled_step",
    "t_c",
    "forced",
    "corridor_cells",
    "corridor_x_m",
    "corridor_y_m",
    "dist_at_open_m",
    "pursued",
    "why_not",
    "arrived_step",
    "waited_steps",
    "travel_steps",
    "travel_new_cells",
    "outcome",
    "closed_step",
];

/// Columns of `progress.csv`, in order.
pub const PROGRESS_HEADER: [&str; 6] =
    ["map", "strategy", "seed", "step", "global_coverage", "shared_coverage"];

/// Which trial a row belongs to.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TrialKey {
    /// Map name.
    pub map: String,
    /// Strategy.
    pub strategy: Strategy,
    /// Seed.
    pub seed: u64,
}

impl std::fmt::Display for TrialKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} seed {}", self.map, self.strategy, self.seed)
    }
}

/// One row of `summary.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRow {
    /// The trial.
    pub key: TrialKey,
    /// The team's start cell.
    pub start: Cell,
    /// Whether shared coverage reached the target.
    pub finished: bool,
    /// Steps taken (the finish step when finished).
    pub steps: u64,
    /// Shared coverage at the end.
    pub shared_coverage: f64,
    /// Global coverage at the end.
    pub global_coverage: f64,
    /// Distance per robot, metres; one `;`-separated field in the file.
    pub distance_m: Vec<f64>,
    /// Communication counters.
    pub comm: CommStats,
    /// Planner wall-clock seconds (not reproducible).
    pub planner_s: f64,
    /// Trial wall-clock seconds (not reproducible).
    pub wall_s: f64,
}

/// One row of `progress.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgressSample {
    /// The step (1-based).
    pub step: u64,
    /// Global coverage.
    pub global: f32,
    /// Shared coverage.
    pub shared: f32,
}

impl TrialRow {
    /// The row of a finished trial.
    pub fn from_result(r: &TrialResult) -> Self {
        TrialRow {
            key: TrialKey { map: r.map.clone(), strategy: r.strategy, seed: r.seed },
            start: r.start,
            finished: r.finished,
            steps: r.steps,
            shared_coverage: r.shared_coverage,
            global_coverage: r.global_coverage,
            distance_m: r.distance_m.clone(),
            comm: r.comm.clone(),
            planner_s: r.planner_s,
            wall_s: r.wall_s,
        }
    }

    /// The row's fields as `summary.csv` writes them, in [`SUMMARY_HEADER`] order.
    pub fn to_record(&self) -> Vec<String> {
        let c = &self.comm;
        let distance: Vec<String> = self.distance_m.iter().map(f64::to_string).collect();
        vec![
            self.key.map.clone(),
            self.key.strategy.name().to_string(),
            self.key.seed.to_string(),
            self.start.x.to_string(),
            self.start.y.to_string(),
            self.finished.to_string(),
            self.steps.to_string(),
            self.shared_coverage.to_string(),
            self.global_coverage.to_string(),
            self.distance_m.len().to_string(),
            distance.join(";"),
            c.link_ups.to_string(),
            c.exchanges.to_string(),
            c.region_updates.to_string(),
            c.windows_scheduled.to_string(),
            c.windows_attended.to_string(),
            c.windows_successful.to_string(),
            c.windows_missed.to_string(),
            c.forced_rendezvous.to_string(),
            c.meetings.to_string(),
            c.comm_travel_steps.to_string(),
            c.wait_steps.to_string(),
            c.redundant_cells.to_string(),
            c.explore_steps.to_string(),
            c.explore_new_cells.to_string(),
            format!("{:.4}", self.planner_s),
            format!("{:.4}", self.wall_s),
        ]
    }

    fn from_record(rec: &csv::StringRecord) -> Result<Self, String> {
        if rec.len() != SUMMARY_HEADER.len() {
            return Err(format!("{} fields, expected {}", rec.len(), SUMMARY_HEADER.len()));
        }
        let f = |i: usize| &rec[i];
        let num = |i: usize| -> Result<u64, String> {
            f(i).parse().map_err(|_| format!("{}: `{}` is not a count", SUMMARY_HEADER[i], f(i)))
        };
        let small = |i: usize| -> Result<u32, String> {
            f(i).parse().map_err(|_| format!("{}: `{}` is not a count", SUMMARY_HEADER[i], f(i)))
        };
        let coord = |i: usize| -> Result<i32, String> {
            f(i).parse().map_err(|_| format!("{}: `{}` is not a cell", SUMMARY_HEADER[i], f(i)))
        };
        let real = |i: usize, s: &str| -> Result<f64, String> {
            s.parse().map_err(|_| format!("{}: `{s}` is not a number", SUMMARY_HEADER[i]))
        };
        let strategy: Strategy = f(1).parse().map_err(|e| format!("strategy: {e}"))?;
        let finished = match f(5) {
            "true" => true,
            "false" => false,
            other => return Err(format!("finished: `{other}` is not true or false")),
        };
        let distance_m = if f(10).is_empty() {
            Vec::new()
        } else {
            f(10).split(';').map(|s| real(10, s)).collect::<Result<Vec<_>, _>>()?
        };
        let team_size = num(9)? as usize;
        if team_size != distance_m.len() {
            return Err(format!(
                "distance_m has {} values, team_size {team_size}",
                distance_m.len()
            ));
        }
        Ok(TrialRow {
            key: TrialKey { map: f(0).to_string(), strategy, seed: num(2)? },
            start: Cell::new(coord(3)?, coord(4)?),
            finished,
            steps: num(6)?,
            shared_coverage: real(7, f(7))?,
            global_coverage: real(8, f(8))?,
            distance_m,
            comm: CommStats {
                link_ups: small(11)?,
                exchanges: small(12)?,
                region_updates: small(13)?,
                windows_scheduled: small(14)?,
                windows_attended: small(15)?,
                windows_successful: small(16)?,
                windows_missed: small(17)?,
                forced_rendezvous: small(18)?,
                meetings: small(19)?,
                comm_travel_steps: num(20)?,
                wait_steps: num(21)?,
                redundant_cells: num(22)?,
                explore_steps: num(23)?,
                explore_new_cells: num(24)?,
            },
            planner_s: real(25, f(25))?,
            wall_s: real(26, f(26))?,
        })
    }
}

/// The coverage samples of a trial: every step that is a multiple of
/// [`PROGRESS_EVERY_STEPS`], and the final step.
pub fn progress_samples(r: &TrialResult) -> Vec<ProgressSample> {
    let n = r.progress.len();
    r.progress
        .iter()
        .enumerate()
        .filter(|(i, s)| s.step.is_multiple_of(PROGRESS_EVERY_STEPS) || i + 1 == n)
        .map(|(_, s)| ProgressSample { step: s.step, global: s.global, shared: s.shared })
        .collect()
}

fn progress_record(key: &TrialKey, s: &ProgressSample) -> [String; 6] {
    [
        key.map.clone(),
        key.strategy.name().to_string(),
        key.seed.to_string(),
        s.step.to_string(),
        s.global.to_string(),
        s.shared.to_string(),
    ]
}

/// The `windows.csv` row of `w`, a window or meeting of trial `key`.
fn window_record(key: &TrialKey, w: &WindowRecord) -> Vec<String> {
    fn join<T>(w: &WindowRecord, f: impl Fn(&RobotWindow) -> T) -> String
    where
        T: ToString,
    {
        w.robots.iter().map(|r| f(r).to_string()).collect::<Vec<_>>().join(";")
    }
    fn opt<T: ToString>(v: Option<T>) -> String {
        v.map(|x| x.to_string()).unwrap_or_default()
    }
    let center = w.corridor_center_m;
    vec![
        key.map.clone(),
        key.strategy.name().to_string(),
        key.seed.to_string(),
        w.kind.name().to_string(),
        join(w, |r| r.robot),
        w.scheduled_step.to_string(),
        w.t_c.to_string(),
        w.forced.to_string(),
        w.corridor_cells.to_string(),
        opt(center.map(|c| c[0])),
        opt(center.map(|c| c[1])),
        join(w, |r| opt(r.dist_at_open_m)),
        join(w, |r| r.pursued),
        join(w, |r| r.why_not.map(WhyNot::name).unwrap_or_default()),
        join(w, |r| opt(r.arrived_step)),
        join(w, |r| r.waited_steps),
        join(w, |r| r.travel_steps),
        join(w, |r| r.travel_new_cells),
        w.outcome.name().to_string(),
        w.closed_step.to_string(),
    ]
}

/// Reads a `windows.csv` row back (the inverse of [`window_record`]).
fn parse_window(rec: &csv::StringRecord) -> Result<(TrialKey, WindowRecord), String> {
    if rec.len() != WINDOWS_HEADER.len() {
        return Err(format!("{} fields, expected {}", rec.len(), WINDOWS_HEADER.len()));
    }
    let bad = |i: usize, v: &str| format!("{}: `{v}` is not valid", WINDOWS_HEADER[i]);
    let num = |i: usize| -> Result<u64, String> { rec[i].parse().map_err(|_| bad(i, &rec[i])) };
    let boolean = |i: usize, v: &str| match v {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(bad(i, v)),
    };
    let real = |i: usize, v: &str| -> Result<Option<f64>, String> {
        if v.is_empty() { Ok(None) } else { v.parse().map(Some).map_err(|_| bad(i, v)) }
    };
    let robots: Vec<usize> =
        rec[4].split(';').map(|v| v.parse().map_err(|_| bad(4, v))).collect::<Result<_, _>>()?;
    // Column `i` split into one value per robot.
    let per_robot = |i: usize| -> Result<Vec<&str>, String> {
        let values: Vec<&str> = rec[i].split(';').collect();
        if values.len() == robots.len() {
            Ok(values)
        } else {
            Err(format!(
                "{}: {} values for {} robots",
                WINDOWS_HEADER[i],
                values.len(),
                robots.len()
            ))
        }
    };
    let (dist, pursued, why) = (per_robot(11)?, per_robot(12)?, per_robot(13)?);
    let (arrived, waited) = (per_robot(14)?, per_robot(15)?);
    let (travel, new_cells) = (per_robot(16)?, per_robot(17)?);
    let count = |i: usize, v: &str| -> Result<u64, String> { v.parse().map_err(|_| bad(i, v)) };
    let mut per = Vec::with_capacity(robots.len());
    for (k, &robot) in robots.iter().enumerate() {
        per.push(RobotWindow {
            robot,
            dist_at_open_m: real(11, dist[k])?,
            pursued: boolean(12, pursued[k])?,
            why_not: match why[k] {
                "" => None,
                v => Some(WhyNot::from_name(v).ok_or_else(|| bad(13, v))?),
            },
            arrived_step: match arrived[k] {
                "" => None,
                v => Some(count(14, v)?),
            },
            waited_steps: count(15, waited[k])?,
            travel_steps: count(16, travel[k])?,
            travel_new_cells: count(17, new_cells[k])?,
        });
    }
    let (x, y) = (real(9, &rec[9])?, real(10, &rec[10])?);
    let key = TrialKey {
        map: rec[0].to_string(),
        strategy: rec[1].parse().map_err(|e| format!("strategy: {e}"))?,
        seed: num(2)?,
    };
    let window = WindowRecord {
        kind: WindowKind::from_name(&rec[3]).ok_or_else(|| bad(3, &rec[3]))?,
        robots: per,
        scheduled_step: num(5)?,
        t_c: num(6)?,
        forced: boolean(7, &rec[7])?,
        corridor_cells: num(8)? as usize,
        corridor_center_m: x.zip(y).map(|(x, y)| [x, y]),
        outcome: WindowOutcome::from_name(&rec[18]).ok_or_else(|| bad(18, &rec[18]))?,
        closed_step: num(19)?,
    };
    Ok((key, window))
}

/// A finished trial: its summary row, coverage samples and window records.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRecord {
    /// The `summary.csv` row.
    pub row: TrialRow,
    /// The `progress.csv` rows.
    pub progress: Vec<ProgressSample>,
    /// The `windows.csv` rows, in the trial's canonical order (empty for a strategy that
    /// keeps none).
    pub windows: Vec<WindowRecord>,
}

impl TrialRecord {
    /// The record of a finished trial.
    pub fn from_result(r: &TrialResult) -> Self {
        TrialRecord {
            row: TrialRow::from_result(r),
            progress: progress_samples(r),
            windows: r.windows.clone(),
        }
    }
}

/// Whether a run of `strategies` writes `windows.csv`: some strategy keeps window records.
pub fn has_windows(strategies: &[Strategy]) -> bool {
    strategies.iter().any(|s| s.records_windows())
}

/// Appends finished trials to `summary.csv`, `progress.csv` and (when the run has it)
/// `windows.csv`, flushing after each trial so an interrupted run keeps every trial that
/// ended. A trial's progress and window rows are written before its summary row: a trial
/// counts as done only once its summary row is complete, and by then its other rows are on
/// disk.
#[derive(Debug)]
pub struct Appender {
    summary: csv::Writer<File>,
    progress: csv::Writer<File>,
    windows: Option<csv::Writer<File>>,
    dir: PathBuf,
}

impl Appender {
    /// Starts the files in `dir` with `records` already in them (header first), replacing
    /// whatever was there through a temporary file, then keeps them open for appending.
    /// `windows`: whether the run has `windows.csv`.
    ///
    /// # Errors
    /// When a file cannot be written; the error names it.
    pub fn start(dir: &Path, records: &[&TrialRecord], windows: bool) -> anyhow::Result<Self> {
        write_all(dir, records, windows)?;
        let open = |name: &str| -> anyhow::Result<csv::Writer<File>> {
            let path = dir.join(name);
            let file = OpenOptions::new()
                .append(true)
                .open(&path)
                .with_context(|| format!("{}: cannot open for appending", path.display()))?;
            Ok(csv::WriterBuilder::new().has_headers(false).from_writer(file))
        };
        Ok(Appender {
            summary: open(SUMMARY_FILE)?,
            progress: open(PROGRESS_FILE)?,
            windows: if windows { Some(open(WINDOWS_FILE)?) } else { None },
            dir: dir.to_path_buf(),
        })
    }

    /// Appends one trial to the files and flushes them.
    ///
    /// # Errors
    /// When a file cannot be written; the error names it.
    pub fn append(&mut self, record: &TrialRecord) -> anyhow::Result<()> {
        let progress_path = || self.dir.join(PROGRESS_FILE).display().to_string();
        for s in &record.progress {
            self.progress
                .write_record(progress_record(&record.row.key, s))
                .with_context(|| format!("{}: cannot append", progress_path()))?;
        }
        self.progress.flush().with_context(|| format!("{}: cannot flush", progress_path()))?;
        if let Some(w) = self.windows.as_mut() {
            let windows_path = self.dir.join(WINDOWS_FILE);
            (|| -> anyhow::Result<()> {
                for win in &record.windows {
                    w.write_record(window_record(&record.row.key, win))?;
                }
                Ok(w.flush()?)
            })()
            .with_context(|| format!("{}: cannot append", windows_path.display()))?;
        }
        let summary_path = self.dir.join(SUMMARY_FILE);
        self.summary
            .write_record(record.row.to_record())
            .and_then(|()| Ok(self.summary.flush()?))
            .with_context(|| format!("{}: cannot append", summary_path.display()))
    }
}

/// Writes `summary.csv`, `progress.csv` and, when `windows`, `windows.csv` in `dir` with
/// exactly `records`, in the order given, each through a temporary file renamed over the
/// old one (so a reader never sees a half-written file and an interruption keeps the
/// previous version).
///
/// # Errors
/// When a file cannot be written or renamed; the error names it.
pub fn write_all(dir: &Path, records: &[&TrialRecord], windows: bool) -> anyhow::Result<()> {
    write_atomically(&dir.join(SUMMARY_FILE), |w| {
        w.write_record(SUMMARY_HEADER)?;
        for r in records {
            w.write_record(r.row.to_record())?;
        }
        Ok(())
    })?;
    write_atomically(&dir.join(PROGRESS_FILE), |w| {
        w.write_record(PROGRESS_HEADER)?;
        for r in records {
            for s in &r.progress {
                w.write_record(progress_record(&r.row.key, s))?;
            }
        }
        Ok(())
    })?;
    if windows {
        write_atomically(&dir.join(WINDOWS_FILE), |w| {
            w.write_record(WINDOWS_HEADER)?;
            for r in records {
                for win in &r.windows {
                    w.write_record(window_record(&r.row.key, win))?;
                }
            }
            Ok(())
        })?;
    }
    Ok(())
}

/// Writes a CSV file at `path` through `<path>.tmp` and a rename.
///
/// # Errors
/// When the file cannot be written or renamed; the error names it.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut csv::Writer<File>) -> csv::Result<()>,
) -> anyhow::Result<()> {
    let tmp = tmp_path(path);
    let result = (|| -> anyhow::Result<()> {
        let mut w = csv::WriterBuilder::new().has_headers(false).from_path(&tmp)?;
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| anyhow::anyhow!("{}", e.error()))?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)?;
        Ok(())
    })();
    result.with_context(|| format!("{}: cannot write", path.display()))
}

/// `<path>.tmp`.
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// The complete lines of `path`'s text: a last line without its newline was being written
/// when the run stopped and is dropped. A missing file reads as empty.
fn complete_lines(path: &Path) -> anyhow::Result<Option<Vec<u8>>> {
    let mut bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("{}: cannot read", path.display())),
    };
    let keep = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    bytes.truncate(keep);
    Ok(Some(bytes))
}

/// Reads the complete rows of `dir/summary.csv` (a truncated last line is ignored; a missing
/// file has no rows) with the line number of each.
///
/// # Errors
/// When the file cannot be read, its header is not mace's, or a complete row is malformed;
/// the message names the file and line.
pub fn read_summary(dir: &Path) -> anyhow::Result<Vec<(u64, TrialRow)>> {
    let path = dir.join(SUMMARY_FILE);
    let Some(bytes) = complete_lines(&path)? else { return Ok(Vec::new()) };
    let shown = path.display();
    let mut rows = Vec::new();
    for (line, rec) in records(&bytes, &SUMMARY_HEADER, &path)? {
        let row = TrialRow::from_record(&rec)
            .map_err(|e| anyhow::anyhow!("{shown}: line {line}: {e}"))?;
        rows.push((line, row));
    }
    Ok(rows)
}

/// Reads the complete rows of `dir/progress.csv` as `(trial, sample)` pairs, in file order.
///
/// # Errors
/// As [`read_summary`].
pub fn read_progress(dir: &Path) -> anyhow::Result<Vec<(TrialKey, ProgressSample)>> {
    let path = dir.join(PROGRESS_FILE);
    let Some(bytes) = complete_lines(&path)? else { return Ok(Vec::new()) };
    let shown = path.display();
    let mut out = Vec::new();
    for (line, rec) in records(&bytes, &PROGRESS_HEADER, &path)? {
        let parse = || -> Result<(TrialKey, ProgressSample), String> {
            if rec.len() != PROGRESS_HEADER.len() {
                return Err(format!("{} fields, expected {}", rec.len(), PROGRESS_HEADER.len()));
            }
            let bad = |i: usize| format!("{}: `{}` is not valid", PROGRESS_HEADER[i], &rec[i]);
            let strategy = rec[1].parse().map_err(|_| bad(1))?;
            let key = TrialKey {
                map: rec[0].to_string(),
                strategy,
                seed: rec[2].parse().map_err(|_| bad(2))?,
            };
            let sample = ProgressSample {
                step: rec[3].parse().map_err(|_| bad(3))?,
                global: rec[4].parse().map_err(|_| bad(4))?,
                shared: rec[5].parse().map_err(|_| bad(5))?,
            };
            Ok((key, sample))
        };
        out.push(parse().map_err(|e| anyhow::anyhow!("{shown}: line {line}: {e}"))?);
    }
    Ok(out)
}

/// Reads the complete rows of `dir/windows.csv` as `(trial, window)` pairs, in file order (a
/// missing file has none).
///
/// # Errors
/// As [`read_summary`].
pub fn read_windows(dir: &Path) -> anyhow::Result<Vec<(TrialKey, WindowRecord)>> {
    let path = dir.join(WINDOWS_FILE);
    let Some(bytes) = complete_lines(&path)? else { return Ok(Vec::new()) };
    let shown = path.display();
    let mut out = Vec::new();
    for (line, rec) in records(&bytes, &WINDOWS_HEADER, &path)? {
        out.push(parse_window(&rec).map_err(|e| anyhow::anyhow!("{shown}: line {line}: {e}"))?);
    }
    Ok(out)
}

/// The records after the header, with their line numbers; the header must be `header`.
fn records(
    bytes: &[u8],
    header: &[&str],
    path: &Path,
) -> anyhow::Result<Vec<(u64, csv::StringRecord)>> {
    let shown = path.display();
    let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(bytes);
    let mut out = Vec::new();
    for (i, rec) in reader.records().enumerate() {
        let rec = rec.with_context(|| format!("{shown}: malformed CSV"))?;
        let line = rec.position().map_or(i as u64 + 1, |p| p.line());
        if i == 0 {
            if rec.iter().ne(header.iter().copied()) {
                let name = path.file_name().unwrap_or_default().to_string_lossy();
                bail!("{shown}: line 1: not a mace {name} header");
            }
            continue;
        }
        out.push((line, rec));
    }
    Ok(out)
}

/// Writes `text` to `path` through `<path>.tmp` and a rename.
///
/// # Errors
/// When the file cannot be written or renamed; the error names it.
pub fn write_text_atomically(path: &Path, text: &str) -> anyhow::Result<()> {
    let tmp = tmp_path(path);
    let result = (|| -> std::io::Result<()> {
        let mut f = File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.with_context(|| format!("{}: cannot write", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(seed: u64) -> TrialRow {
        TrialRow {
            key: TrialKey { map: "m".into(), strategy: Strategy::Mace, seed },
            start: Cell::new(3, 4),
            finished: true,
            steps: 120,
            shared_coverage: 0.990_123_456_789_012_3,
            global_coverage: 1.0,
            distance_m: vec![10.5, 1.0 / 3.0, 0.0],
            comm: CommStats { link_ups: 2, meetings: 1, ..CommStats::default() },
            planner_s: 0.25,
            wall_s: 1.5,
        }
    }

    fn window(seed: u64) -> WindowRecord {
        let robot = |robot: usize, pursued: bool| RobotWindow {
            robot,
            dist_at_open_m: pursued.then_some(12.5 + seed as f64 / 3.0),
            pursued,
            why_not: (!pursued).then_some(WhyNot::NoRoute),
            arrived_step: pursued.then_some(90),
            waited_steps: 4,
            travel_steps: 30,
            travel_new_cells: 7,
        };
        WindowRecord {
            kind: WindowKind::Window,
            robots: vec![robot(0, true), robot(2, false)],
            scheduled_step: 10,
            t_c: 100 + seed,
            forced: seed % 2 == 1,
            corridor_cells: 3,
            corridor_center_m: Some([1.0 / 3.0, -2.25]),
            outcome: WindowOutcome::MetOnePursuing,
            closed_step: 95,
        }
    }

    #[test]
    fn window_rows_round_trip_through_text() {
        let key = row(3).key;
        for w in [window(1), window(2), WindowRecord { corridor_center_m: None, ..window(0) }] {
            let rec = csv::StringRecord::from(window_record(&key, &w));
            assert_eq!(rec.len(), WINDOWS_HEADER.len());
            let (k, back) = parse_window(&rec).unwrap();
            assert_eq!((k, &back), (key.clone(), &w));
            assert_eq!(window_record(&key, &back), window_record(&key, &w));
        }
        let text = window_record(&key, &window(1));
        assert_eq!(text[4], "0;2");
        assert_eq!(text[13], ";no_route", "empty when pursued");
        assert_eq!(text[14], "90;", "empty when it never arrived");
        let mut bad = text.clone();
        bad[12] = "true".into();
        let e = parse_window(&csv::StringRecord::from(bad)).unwrap_err();
        assert!(e.starts_with("pursued: 1 values for 2 robots"), "{e}");
    }

    #[test]
    fn rows_round_trip_through_text() {
        let r = row(7);
        let rec = csv::StringRecord::from(r.to_record());
        let back = TrialRow::from_record(&rec).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.to_record(), r.to_record());
    }

    #[test]
    fn malformed_rows_name_the_column() {
        let mut fields = row(1).to_record();
        fields[5] = "yes".into();
        let e = TrialRow::from_record(&csv::StringRecord::from(fields)).unwrap_err();
        assert!(e.starts_with("finished:"), "{e}");
        let mut fields = row(1).to_record();
        fields[9] = "2".into();
        let e = TrialRow::from_record(&csv::StringRecord::from(fields)).unwrap_err();
        assert!(e.contains("team_size 2"), "{e}");
    }

    #[test]
    fn a_truncated_last_line_is_ignored_and_appends_follow() {
        let dir = std::env::temp_dir().join(format!("mace-csv-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let records: Vec<TrialRecord> = (0..3)
            .map(|s| TrialRecord {
                row: row(s),
                progress: vec![ProgressSample { step: 10, global: 0.5, shared: 0.25 }],
                windows: vec![window(s)],
            })
            .collect();
        let mut app = Appender::start(&dir, &[&records[0]], true).unwrap();
        app.append(&records[1]).unwrap();
        drop(app);
        // Half a row, as a killed run leaves it.
        let mut f = OpenOptions::new().append(true).open(dir.join(SUMMARY_FILE)).unwrap();
        f.write_all(b"m,mace,2,3,4,tr").unwrap();
        let rows = read_summary(&dir).unwrap();
        assert_eq!(rows.iter().map(|(_, r)| r.key.seed).collect::<Vec<_>>(), [0, 1]);
        assert_eq!(rows[1].0, 3, "line numbers count the header");
        assert_eq!(read_progress(&dir).unwrap().len(), 2);
        assert_eq!(read_windows(&dir).unwrap().len(), 2);
        let mut app = Appender::start(&dir, &[&records[0], &records[1]], true).unwrap();
        app.append(&records[2]).unwrap();
        let rows = read_summary(&dir).unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2].1, records[2].row);
        let windows = read_windows(&dir).unwrap();
        assert_eq!(windows[2], (records[2].row.key.clone(), records[2].windows[0].clone()));
        std::fs::write(dir.join(SUMMARY_FILE), "a,b\n").unwrap();
        let e = read_summary(&dir).unwrap_err();
        assert!(format!("{e:#}").contains("line 1: not a mace"), "{e:#}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn samples_every_k_steps_and_the_last() {
        let result = TrialResult {
            map: "m".into(),
            strategy: Strategy::Opportunistic,
            seed: 0,
            start: Cell::new(0, 0),
            finished: true,
            steps: 23,
            global_coverage: 1.0,
            shared_coverage: 1.0,
            distance_m: vec![],
            comm: CommStats::default(),
            progress: (0..=23)
                .map(|s| mace_sim::StepRecord { step: s, global: 0.0, shared: 0.0 })
                .collect(),
            windows: Vec::new(),
            planner_s: 0.0,
            wall_s: 0.0,
        };
        let steps: Vec<u64> = progress_samples(&result).iter().map(|s| s.step).collect();
        assert_eq!(steps, [0, 10, 20, 23]);
    }
}
