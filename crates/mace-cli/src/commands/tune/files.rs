//! The files of a tuning directory other than the Markdown: `tune.yaml` (the manifest
//! `--resume` checks), `trials.csv` (one row per trial, appended as each ends: what
//! `--resume` reads back), `tuning.csv` (one row per configuration) and the chosen
//! overlays `tuned*.yaml`.

use super::grid::{Axes, Point};
use super::select::{Outcome, Row};
use crate::commands::run::csv_out::write_text_atomically;
use crate::commands::run::manifest::MapEntry;
use crate::error::bad_input;
use anyhow::Context as _;
use mace_sim::Strategy;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

/// File name of the manifest.
pub const MANIFEST_FILE: &str = "tune.yaml";
/// File name of the per-trial outcomes.
pub const TRIALS_FILE: &str = "trials.csv";
/// File name of the per-configuration rows.
pub const TUNING_CSV: &str = "tuning.csv";
/// Version of `tune.yaml`.
pub const FORMAT_VERSION: u32 = 1;

/// One map of a tune, as `tune.yaml` records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneMap {
    /// The map, its fingerprint and its resolved config, as in `run.yaml`.
    pub map: MapEntry,
    /// `Δc0`, the untuned `Δc` the default grid is relative to.
    pub base_interval_steps: u64,
    /// Where `Δc0` came from, in words.
    pub base_interval_source: String,
    /// Stage 1's axes.
    pub stage1: Axes,
}

/// The contents of `tune.yaml`: everything the trials and the choice depend on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneManifest {
    /// [`FORMAT_VERSION`].
    pub format: u32,
    /// The command that made the directory (not compared on `--resume`).
    pub command: String,
    /// The maps.
    pub maps: Vec<TuneMap>,
    /// The tuned strategies, in registry order.
    pub strategies: Vec<Strategy>,
    /// First tuning seed.
    pub seed_base: u64,
    /// Seeds of the last stage.
    pub seeds: u64,
    /// Seeds of stage 1 when there are two stages.
    pub screen_seeds: u64,
    /// 1 or 2.
    pub stages: u8,
    /// Whether Opportunistic runs on the tuning seeds as the reference.
    pub reference: bool,
}

impl TuneManifest {
    /// The manifest as YAML.
    pub fn to_yaml(&self) -> String {
        serde_yaml::to_string(self).unwrap_or_default()
    }

    /// Reads `dir/tune.yaml`.
    ///
    /// # Errors
    /// Bad input when it is missing or not a tune manifest.
    pub fn read(dir: &Path) -> anyhow::Result<TuneManifest> {
        let path = dir.join(MANIFEST_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            bad_input(format!(
                "--resume: {}: cannot read ({e}); --out must name the directory of an \
                 interrupted `mace tune`",
                path.display()
            ))
        })?;
        serde_yaml::from_str(&text)
            .map_err(|e| bad_input(format!("{}: not a mace tune manifest: {e}", path.display())))
    }

    /// Where `self` differs from `other`, command aside: the path of the first field that
    /// differs (`maps[0].map.config.windows.slack_steps`), or `None` when they agree.
    pub fn difference(&self, other: &TuneManifest) -> Option<String> {
        let value = |m: &TuneManifest| {
            serde_yaml::to_value(TuneManifest { command: String::new(), ..m.clone() })
                .unwrap_or(serde_yaml::Value::Null)
        };
        first_difference(&value(self), &value(other), String::new())
    }
}

fn first_difference(a: &serde_yaml::Value, b: &serde_yaml::Value, at: String) -> Option<String> {
    use serde_yaml::Value;
    match (a, b) {
        (Value::Mapping(x), Value::Mapping(y)) => {
            for (k, va) in x {
                let name = k.as_str().map_or_else(|| format!("{k:?}"), str::to_string);
                let path = if at.is_empty() { name } else { format!("{at}.{name}") };
                match y.get(k) {
                    Some(vb) => {
                        if let Some(d) = first_difference(va, vb, path) {
                            return Some(d);
                        }
                    }
                    None => return Some(path),
                }
            }
            (x.len() != y.len()).then_some(at)
        }
        (Value::Sequence(x), Value::Sequence(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(k, (va, vb))| first_difference(va, vb, format!("{at}[{k}]"))),
        _ => (a != b).then_some(at),
    }
}

/// Which trial a `trials.csv` row is: the map, the strategy, the window parameters and the
/// seed (a trial is determined by these and the map's config, so a configuration that two
/// stages share runs its common seeds once).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TrialId {
    /// Map name.
    pub map: String,
    /// Strategy.
    pub strategy: Strategy,
    /// `Δc`.
    pub interval_steps: u64,
    /// `δ`.
    pub lookahead_steps: u64,
    /// `missed_limit`.
    pub missed_limit: u32,
    /// Seed.
    pub seed: u64,
}

impl TrialId {
    /// The trial of `strategy` on `map` at `point` with `seed`.
    pub fn new(map: &str, strategy: Strategy, point: &Point, seed: u64) -> Self {
        TrialId {
            map: map.to_string(),
            strategy,
            interval_steps: point.interval_steps,
            lookahead_steps: point.lookahead_steps,
            missed_limit: point.missed_limit,
            seed,
        }
    }
}

/// Columns of `trials.csv`.
pub const TRIALS_HEADER: [&str; 12] = [
    "map",
    "strategy",
    "interval_steps",
    "lookahead_steps",
    "missed_limit",
    "seed",
    "finished",
    "steps",
    "windows_scheduled",
    "windows_attended",
    "windows_successful",
    "forced_rendezvous",
];

fn trial_record(id: &TrialId, o: &Outcome) -> Vec<String> {
    vec![
        id.map.clone(),
        id.strategy.name().to_string(),
        id.interval_steps.to_string(),
        id.lookahead_steps.to_string(),
        id.missed_limit.to_string(),
        id.seed.to_string(),
        o.finished.to_string(),
        o.steps.to_string(),
        o.windows_scheduled.to_string(),
        o.windows_attended.to_string(),
        o.windows_successful.to_string(),
        o.forced_rendezvous.to_string(),
    ]
}

fn parse_trial(rec: &csv::StringRecord) -> Result<(TrialId, Outcome), String> {
    if rec.len() != TRIALS_HEADER.len() {
        return Err(format!("{} fields, expected {}", rec.len(), TRIALS_HEADER.len()));
    }
    let num = |k: usize| -> Result<u64, String> {
        rec[k]
            .parse::<u64>()
            .map_err(|_| format!("{}: `{}` is not a number", TRIALS_HEADER[k], &rec[k]))
    };
    let strategy: Strategy = rec[1].parse().map_err(|e| format!("strategy: {e}"))?;
    let finished = match &rec[6] {
        "true" => true,
        "false" => false,
        other => return Err(format!("finished: `{other}` is not true or false")),
    };
    let id = TrialId {
        map: rec[0].to_string(),
        strategy,
        interval_steps: num(2)?,
        lookahead_steps: num(3)?,
        missed_limit: u32::try_from(num(4)?).map_err(|e| e.to_string())?,
        seed: num(5)?,
    };
    let outcome = Outcome {
        finished,
        steps: num(7)?,
        windows_scheduled: num(8)?,
        windows_attended: num(9)?,
        windows_successful: num(10)?,
        forced_rendezvous: num(11)?,
    };
    Ok((id, outcome))
}

/// The trials `dir/trials.csv` holds (none when the file is absent). A last line without
/// its newline (a tune killed while writing it) is ignored.
///
/// # Errors
/// Bad input when a complete line is not a trial row.
pub fn read_trials(dir: &Path) -> anyhow::Result<BTreeMap<TrialId, Outcome>> {
    let path = dir.join(TRIALS_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(BTreeMap::new()),
        Err(e) => return Err(bad_input(format!("{}: cannot read: {e}", path.display()))),
    };
    let complete = match text.rfind('\n') {
        Some(end) => &text[..=end],
        None => "",
    };
    let mut reader =
        csv::ReaderBuilder::new().has_headers(true).flexible(true).from_reader(complete.as_bytes());
    let mut out = BTreeMap::new();
    for (k, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        let (id, outcome) = parse_trial(&rec)
            .map_err(|e| bad_input(format!("{}: line {}: {e}", path.display(), k + 2)))?;
        out.insert(id, outcome);
    }
    Ok(out)
}

/// Appends trials to `trials.csv`, one flushed line each.
#[derive(Debug)]
pub struct TrialAppender {
    writer: csv::Writer<File>,
    path: PathBuf,
}

impl TrialAppender {
    /// Rewrites `dir/trials.csv` with `done` (dropping a partial last line) and opens it
    /// for appending.
    ///
    /// # Errors
    /// When the file cannot be written.
    pub fn start(dir: &Path, done: &BTreeMap<TrialId, Outcome>) -> anyhow::Result<Self> {
        let path = dir.join(TRIALS_FILE);
        write_text_atomically(&path, &trials_text(done.iter())?)?;
        let file = OpenOptions::new()
            .append(true)
            .open(&path)
            .with_context(|| format!("{}: cannot open for appending", path.display()))?;
        Ok(Self { writer: csv::WriterBuilder::new().has_headers(false).from_writer(file), path })
    }

    /// Appends one trial.
    ///
    /// # Errors
    /// When the file cannot be written.
    pub fn append(&mut self, id: &TrialId, outcome: &Outcome) -> anyhow::Result<()> {
        self.writer
            .write_record(trial_record(id, outcome))
            .and_then(|()| self.writer.flush().map_err(csv::Error::from))
            .with_context(|| format!("{}: cannot append", self.path.display()))
    }
}

/// `trials.csv` holding `trials`, header first.
pub fn trials_text<'a>(
    trials: impl Iterator<Item = (&'a TrialId, &'a Outcome)>,
) -> anyhow::Result<String> {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    w.write_record(TRIALS_HEADER)?;
    for (id, o) in trials {
        w.write_record(trial_record(id, o))?;
    }
    Ok(String::from_utf8(w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?)?)
}

/// Columns of `tuning.csv`.
pub const TUNING_HEADER: [&str; 21] = [
    "map",
    "strategy",
    "stage",
    "seed_base",
    "seeds",
    "interval_steps",
    "lookahead_steps",
    "lookahead_fraction",
    "missed_limit",
    "trials",
    "finished",
    "mean_finish_steps",
    "windows_attended_per_trial",
    "windows_successful_per_trial",
    "windows_scheduled_per_trial",
    "forced_per_trial",
    "active",
    "opportunistic_mean_finish_steps",
    "vs_opportunistic_pct",
    "stage2_centre",
    "chosen",
];

/// What the rule made of a row, for the `stage2_centre` and `chosen` columns and the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Marks {
    /// Stage 1's choice, which stage 2 is built around.
    pub stage2_centre: bool,
    /// The final choice.
    pub chosen: bool,
}

/// `tuning.csv`: one line per row, in the order given.
///
/// # Errors
/// Only if the CSV writer fails.
pub fn tuning_csv(rows: &[(Row, Marks)]) -> anyhow::Result<String> {
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    w.write_record(TUNING_HEADER)?;
    for (r, m) in rows {
        w.write_record([
            r.map.clone(),
            r.strategy.name().to_string(),
            r.stage.to_string(),
            r.seed_base.to_string(),
            r.seeds.to_string(),
            r.point.interval_steps.to_string(),
            r.point.lookahead_steps.to_string(),
            r.point.fraction.to_string(),
            r.point.missed_limit.to_string(),
            r.seeds.to_string(),
            r.finished.to_string(),
            r.mean_finish().to_string(),
            r.attended_per_trial().to_string(),
            r.successful_per_trial().to_string(),
            r.scheduled_per_trial().to_string(),
            r.forced_per_trial().to_string(),
            r.active().to_string(),
            opt(r.opportunistic_mean),
            opt(r.vs_opportunistic_pct()),
            m.stage2_centre.to_string(),
            m.chosen.to_string(),
        ])?;
    }
    Ok(String::from_utf8(w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?)?)
}

/// The name of the overlay chosen for `map` and `strategy`: `tuned.yaml` for a tune of one
/// map and one strategy, else `tuned-<map>.yaml`, `tuned-<strategy>.yaml` or
/// `tuned-<map>-<strategy>.yaml` (the part that varies).
pub fn tuned_name(map: &str, strategy: Strategy, maps: usize, strategies: usize) -> String {
    let mut name = String::from("tuned");
    if maps > 1 {
        name.push('-');
        name.push_str(map);
    }
    if strategies > 1 {
        name.push('-');
        name.push_str(strategy.name());
    }
    name.push_str(".yaml");
    name
}

/// The overlay of the chosen `row`: a comment header (map, seeds, rule, the result) and the
/// three `windows` fields, which `mace run --map MAP --config FILE` lays over the map's own
/// config. `entry` is the map as the tune resolved it (its config layers are named in the
/// header); `file` is where the overlay is written, for the command in the header.
pub fn tuned_yaml(row: &Row, entry: &MapEntry, file: &Path, seeds_text: &str) -> String {
    let p = &row.point;
    let mut text = format!(
        "# Chosen by `mace tune` for map `{}` ({}), strategy {}.\n\
         # Stage {} on tuning seeds {seeds_text} (none of the reported seeds 0-99).\n\
         # Rule: the lowest mean finish step among the configurations in which {} attends on\n\
         # average at least one window per robot per trial (windows_attended >= {} per trial);\n\
         # ties to the smaller interval_steps, then lookahead_steps, then missed_limit.\n\
         # Result: mean finish {} steps, {} of {} finished, {:.1} windows attended per trial",
        entry.name,
        entry.source,
        row.strategy.name(),
        row.stage,
        row.strategy.name(),
        row.team_size,
        crate::stats::fmt_steps(row.mean_finish()),
        row.finished,
        row.seeds,
        row.attended_per_trial(),
    );
    if let Some(v) = row.vs_opportunistic_pct() {
        text.push_str(&format!(", {} vs Opportunistic", crate::stats::fmt_pct(v)));
    }
    text.push_str(&format!(
        ".\n# Tuned over: {}.\n# Use: mace run --map {} --config {}",
        entry.config_source,
        entry.spec,
        file.display()
    ));
    if entry.config_layers.len() > 1 {
        text.push_str(
            "\n# (the tune laid --config/--set layers over the map's own config: lay them again\n\
             # with --set, as mace run takes one --config)",
        );
    }
    text.push_str(&format!(
        "\nwindows:\n  interval_steps: {}\n  lookahead_steps: {}\n  missed_limit: {}\n",
        p.interval_steps, p.lookahead_steps, p.missed_limit
    ));
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::tune::grid::Fraction;

    fn id(seed: u64) -> TrialId {
        TrialId {
            map: "room".into(),
            strategy: Strategy::Mace,
            interval_steps: 40,
            lookahead_steps: 6,
            missed_limit: 2,
            seed,
        }
    }

    fn outcome(steps: u64) -> Outcome {
        Outcome {
            finished: steps < 3000,
            steps,
            windows_scheduled: 4,
            windows_attended: 3,
            windows_successful: 2,
            forced_rendezvous: 1,
        }
    }

    #[test]
    fn trials_round_trip_and_a_partial_line_is_dropped() {
        let dir = std::env::temp_dir().join(format!("mace-tune-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mut done = BTreeMap::new();
        done.insert(id(100), outcome(250));
        let mut app = TrialAppender::start(&dir, &done).unwrap();
        app.append(&id(101), &outcome(3000)).unwrap();
        drop(app);
        let back = read_trials(&dir).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[&id(101)], outcome(3000));
        // A line cut short: ignored, and the next start drops it from the file.
        let path = dir.join(TRIALS_FILE);
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str("room,mace,40,6,2,102,tr");
        std::fs::write(&path, &text).unwrap();
        let back = read_trials(&dir).unwrap();
        assert_eq!(back.len(), 2);
        TrialAppender::start(&dir, &back).unwrap();
        assert!(std::fs::read_to_string(&path).unwrap().ends_with("1\n"));
        // A broken complete line is bad input naming the line.
        std::fs::write(&path, format!("{text}ue,9\n")).unwrap();
        let err = read_trials(&dir).unwrap_err();
        assert!(crate::error::is_bad_input(&err), "{err:#}");
        assert!(format!("{err:#}").contains("line 4"), "{err:#}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn manifest_differences_name_the_field() {
        let base = TuneManifest {
            format: FORMAT_VERSION,
            command: "mace tune".into(),
            maps: Vec::new(),
            strategies: vec![Strategy::Mace],
            seed_base: 100,
            seeds: 20,
            screen_seeds: 10,
            stages: 2,
            reference: true,
        };
        let other = TuneManifest { command: "other".into(), ..base.clone() };
        assert_eq!(base.difference(&other), None);
        let other = TuneManifest { seeds: 4, ..base.clone() };
        assert_eq!(base.difference(&other).as_deref(), Some("seeds"));
        let other =
            TuneManifest { strategies: vec![Strategy::Mace, Strategy::Rendezvous], ..base.clone() };
        assert_eq!(base.difference(&other).as_deref(), Some("strategies"));
        let _ = Fraction(1);
    }

    #[test]
    fn overlay_names() {
        assert_eq!(tuned_name("maze", Strategy::Mace, 1, 1), "tuned.yaml");
        assert_eq!(tuned_name("maze", Strategy::Mace, 2, 1), "tuned-maze.yaml");
        assert_eq!(tuned_name("maze", Strategy::Mace, 1, 2), "tuned-mace.yaml");
        assert_eq!(tuned_name("maze", Strategy::Mace, 2, 2), "tuned-maze-mace.yaml");
    }
}
