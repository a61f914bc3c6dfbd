//! The per-trial CSV files of a run directory: `summary.csv` (one row per trial) and
//! `progress.csv` (coverage every [`PROGRESS_EVERY_STEPS`] steps per trial), their rows as
//! plain structs, appending as trials end, reading back for `--resume` and `mace merge`, and
//! the final rewrite in canonical trial order. It does not decide that order (the caller
//! passes the rows sorted) nor compute statistics.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so a row read back and
//! written again is the same text: a resumed or merged run reproduces an uninterrupted run's
//! files byte for byte, except the two wall-clock columns (`planner_s`, `wall_s`), which no
//! two runs share.

use anyhow::{Context as _, bail};
use mace_core::Cell;
use mace_sim::{CommStats, Strategy, TrialResult};
use std::fs::{File, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// File name of the per-trial summary.
pub const SUMMARY_FILE: &str = "summary.csv";
/// File name of the coverage samples.
pub const PROGRESS_FILE: &str = "progress.csv";
/// Coverage is sampled at every step that is a multiple of this, and at the final step.
pub const PROGRESS_EVERY_STEPS: u64 = 10;

/// Columns of `summary.csv`, in order.
pub const SUMMARY_HEADER: [&str; 25] = [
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
    "planner_s",
    "wall_s",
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

    fn to_record(&self) -> Vec<String> {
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
            },
            planner_s: real(23, f(23))?,
            wall_s: real(24, f(24))?,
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

/// A finished trial: its summary row and coverage samples.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRecord {
    /// The `summary.csv` row.
    pub row: TrialRow,
    /// The `progress.csv` rows.
    pub progress: Vec<ProgressSample>,
}

/// Appends finished trials to `summary.csv` and `progress.csv`, flushing after each trial so
/// an interrupted run keeps every trial that ended. A trial's progress rows are written
/// before its summary row: a trial counts as done only once its summary row is complete, and
/// by then its progress rows are on disk.
#[derive(Debug)]
pub struct Appender {
    summary: csv::Writer<File>,
    progress: csv::Writer<File>,
    dir: PathBuf,
}

impl Appender {
    /// Starts both files in `dir` with `records` already in them (header first), replacing
    /// whatever was there through a temporary file, then keeps them open for appending.
    ///
    /// # Errors
    /// When a file cannot be written; the error names it.
    pub fn start(dir: &Path, records: &[&TrialRecord]) -> anyhow::Result<Self> {
        write_all(dir, records)?;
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
            dir: dir.to_path_buf(),
        })
    }

    /// Appends one trial to both files and flushes them.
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
        let summary_path = self.dir.join(SUMMARY_FILE);
        self.summary
            .write_record(record.row.to_record())
            .and_then(|()| Ok(self.summary.flush()?))
            .with_context(|| format!("{}: cannot append", summary_path.display()))
    }
}

/// Writes `summary.csv` and `progress.csv` in `dir` with exactly `records`, in the order
/// given, each through a temporary file renamed over the old one (so a reader never sees a
/// half-written file and an interruption keeps the previous version).
///
/// # Errors
/// When a file cannot be written or renamed; the error names it.
pub fn write_all(dir: &Path, records: &[&TrialRecord]) -> anyhow::Result<()> {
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
    })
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
            })
            .collect();
        let mut app = Appender::start(&dir, &[&records[0]]).unwrap();
        app.append(&records[1]).unwrap();
        drop(app);
        // Half a row, as a killed run leaves it.
        let mut f = OpenOptions::new().append(true).open(dir.join(SUMMARY_FILE)).unwrap();
        f.write_all(b"m,mace,2,3,4,tr").unwrap();
        let rows = read_summary(&dir).unwrap();
        assert_eq!(rows.iter().map(|(_, r)| r.key.seed).collect::<Vec<_>>(), [0, 1]);
        assert_eq!(rows[1].0, 3, "line numbers count the header");
        assert_eq!(read_progress(&dir).unwrap().len(), 2);
        let mut app = Appender::start(&dir, &[&records[0], &records[1]]).unwrap();
        app.append(&records[2]).unwrap();
        let rows = read_summary(&dir).unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2].1, records[2].row);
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
            progress: (1..=23)
                .map(|s| mace_sim::StepRecord { step: s, global: 0.0, shared: 0.0 })
                .collect(),
            planner_s: 0.0,
            wall_s: 0.0,
        };
        let steps: Vec<u64> = progress_samples(&result).iter().map(|s| s.step).collect();
        assert_eq!(steps, [10, 20, 23]);
    }
}
