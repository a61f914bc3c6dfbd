//! What the communication windows (MACE) and meetings (Rendezvous) of a run did, read from
//! its `windows.csv` (one row per window or meeting; the columns are documented in the
//! README's run-directory table) and summarised per map and strategy: windows per trial,
//! how many robots pursued each, how often each case met, how far the robots were from the
//! corridor when the window opened, and what the legs towards the corridors cost and sensed
//! against ordinary exploration legs (`explore_steps`, `explore_new_cells` of
//! `summary.csv`). Makes the `results.md` table and the inputs of the window figure; it
//! draws nothing itself and runs no trial.
//!
//! The unit is one strategy's rows ([`summarise_strategy`]), so any strategy that writes
//! rows — the paper's MACE, a variant, Rendezvous — gets the same table.

use crate::stats;
use anyhow::Context as _;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// File name of the window records in a run directory (written by `csv_out`).
pub use crate::commands::run::csv_out::WINDOWS_FILE;

/// Whether a row is a pair's window or a team meeting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A MACE window of one pair (`window`).
    Window,
    /// A Rendezvous meeting of the whole team (`meeting`).
    Meeting,
}

/// How a window or meeting ended (`outcome`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The pair met while both pursued the window.
    MetBothPursuing,
    /// The pair met while one of them pursued it.
    MetOnePursuing,
    /// The pair met although neither pursued it.
    MetByChance,
    /// The window closed without contact.
    Missed,
    /// The trial ended while the window or meeting was still open.
    OpenAtEnd,
    /// The meeting was held.
    Met,
    /// The meeting timed out.
    TimedOut,
}

/// What an outcome means for a success rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Settled {
    /// Contact was made.
    Met,
    /// Contact was not made.
    Missed,
    /// Undecided: the trial ended first. Left out of success rates.
    Open,
}

impl Outcome {
    fn parse(s: &str) -> Option<Outcome> {
        Some(match s {
            "met_both_pursuing" => Outcome::MetBothPursuing,
            "met_one_pursuing" => Outcome::MetOnePursuing,
            "met_by_chance" => Outcome::MetByChance,
            "missed" => Outcome::Missed,
            "open_at_end" => Outcome::OpenAtEnd,
            "met" => Outcome::Met,
            "timed_out" => Outcome::TimedOut,
            _ => return None,
        })
    }

    /// Met, missed or still open.
    pub fn settled(self) -> Settled {
        match self {
            Outcome::MetBothPursuing
            | Outcome::MetOnePursuing
            | Outcome::MetByChance
            | Outcome::Met => Settled::Met,
            Outcome::Missed | Outcome::TimedOut => Settled::Missed,
            Outcome::OpenAtEnd => Settled::Open,
        }
    }
}

/// One row of `windows.csv`. Per-robot fields hold one value per robot in `robots` order;
/// `None` where the file has an empty value (none, or unknown).
#[derive(Debug, Clone, PartialEq)]
pub struct WindowRow {
    /// Map name.
    pub map: String,
    /// Registered strategy name (`mace`, `rendezvous`, a variant's name).
    pub strategy: String,
    /// Seed.
    pub seed: u64,
    /// Window or meeting.
    pub kind: Kind,
    /// Robot ids, ascending.
    pub robots: Vec<u32>,
    /// Step at which it was scheduled.
    pub scheduled_step: u64,
    /// The window's `t_c` (a meeting's step).
    pub t_c: u64,
    /// A mandatory rendezvous.
    pub forced: bool,
    /// Cells of the corridor (0: none).
    pub corridor_cells: u64,
    /// Centre of the corridor, world metres (y up).
    pub corridor_m: Option<(f64, f64)>,
    /// Per robot: path distance to the corridor at `t_c − δ`, metres.
    pub dist_at_open_m: Vec<Option<f64>>,
    /// Per robot: whether it went for the window.
    pub pursued: Vec<bool>,
    /// Per robot: why it did not (`None` when it did).
    pub why_not: Vec<Option<String>>,
    /// Per robot: step it reached the corridor while pursuing.
    pub arrived_step: Vec<Option<u64>>,
    /// Per robot: steps waited.
    pub waited_steps: Vec<Option<u64>>,
    /// Per robot: robot-steps heading for the window.
    pub travel_steps: Vec<Option<u64>>,
    /// Per robot: new cells sensed on those steps.
    pub travel_new_cells: Vec<Option<u64>>,
    /// How it ended.
    pub outcome: Outcome,
    /// Step it closed.
    pub closed_step: u64,
}

/// The columns [`parse_windows`] needs, by name (others are ignored, so a later column
/// does not break the report).
const COLUMNS: [&str; 20] = [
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

/// Reads `path` (a `windows.csv`).
///
/// # Errors
/// When the file cannot be read or a row does not follow the schema; the error names the
/// file, the line and the column.
pub fn read_windows(path: &Path) -> anyhow::Result<Vec<WindowRow>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    parse_windows(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
}

/// Parses the text of a `windows.csv`.
///
/// # Errors
/// A message naming the line and column of the first value that does not follow the schema.
pub fn parse_windows(text: &str) -> Result<Vec<WindowRow>, String> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| format!("header: {e}"))?.clone();
    let mut at = [0usize; COLUMNS.len()];
    for (k, name) in COLUMNS.iter().enumerate() {
        at[k] = header
            .iter()
            .position(|h| h == *name)
            .ok_or_else(|| format!("no column `{name}` in the header"))?;
    }
    let mut rows = Vec::new();
    for (i, rec) in reader.records().enumerate() {
        // Line 1 is the header.
        let line = i + 2;
        let rec = rec.map_err(|e| format!("line {line}: {e}"))?;
        rows.push(parse_row(&rec, &at).map_err(|e| format!("line {line}: {e}"))?);
    }
    Ok(rows)
}

fn parse_row(rec: &csv::StringRecord, at: &[usize; COLUMNS.len()]) -> Result<WindowRow, String> {
    let field = |k: usize| rec.get(at[k]).unwrap_or("");
    let bad =
        |k: usize, what: &str| format!("column `{}`: `{}` is not {what}", COLUMNS[k], field(k));
    let count = |k: usize| field(k).parse::<u64>().map_err(|_| bad(k, "a count"));
    let boolean = |k: usize, s: &str| match s {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(format!("column `{}`: `{s}` is not true or false", COLUMNS[k])),
    };
    let robots: Vec<u32> = field(4)
        .split(';')
        .map(|s| s.parse::<u32>().map_err(|_| bad(4, "a list of robot ids")))
        .collect::<Result<_, _>>()?;
    let k_robots = robots.len();
    // A per-robot list: one value per robot, empty values `None`.
    let per_robot = |k: usize| -> Result<Vec<&str>, String> {
        let parts: Vec<&str> = field(k).split(';').collect();
        if parts.len() == k_robots {
            Ok(parts)
        } else {
            Err(format!("column `{}`: {} values for {k_robots} robots", COLUMNS[k], parts.len()))
        }
    };
    let opt_counts = |k: usize| -> Result<Vec<Option<u64>>, String> {
        per_robot(k)?
            .into_iter()
            .map(|s| {
                if s.is_empty() {
                    Ok(None)
                } else {
                    s.parse()
                        .map(Some)
                        .map_err(|_| format!("column `{}`: `{s}` is not a count", COLUMNS[k]))
                }
            })
            .collect()
    };
    let metres = |s: &str, k: usize| -> Result<Option<f64>, String> {
        if s.is_empty() {
            return Ok(None);
        }
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(format!("column `{}`: `{s}` is not a distance", COLUMNS[k])),
        }
    };
    let kind = match field(3) {
        "window" => Kind::Window,
        "meeting" => Kind::Meeting,
        _ => return Err(bad(3, "window or meeting")),
    };
    let corridor_m = match (metres(field(9), 9)?, metres(field(10), 10)?) {
        (Some(x), Some(y)) => Some((x, y)),
        _ => None,
    };
    Ok(WindowRow {
        map: field(0).to_string(),
        strategy: field(1).to_string(),
        seed: count(2)?,
        kind,
        robots,
        scheduled_step: count(5)?,
        t_c: count(6)?,
        forced: boolean(7, field(7))?,
        corridor_cells: count(8)?,
        corridor_m,
        dist_at_open_m: per_robot(11)?
            .into_iter()
            .map(|s| metres(s, 11))
            .collect::<Result<_, _>>()?,
        pursued: per_robot(12)?.into_iter().map(|s| boolean(12, s)).collect::<Result<_, _>>()?,
        why_not: per_robot(13)?
            .into_iter()
            .map(|s| (!s.is_empty()).then(|| s.to_string()))
            .collect(),
        arrived_step: opt_counts(14)?,
        waited_steps: opt_counts(15)?,
        travel_steps: opt_counts(16)?,
        travel_new_cells: opt_counts(17)?,
        outcome: Outcome::parse(field(18)).ok_or_else(|| bad(18, "a known outcome"))?,
        closed_step: count(19)?,
    })
}

/// Robot-steps and new cells of ordinary exploration legs of one map and strategy, summed
/// over its trials (`explore_steps`, `explore_new_cells` of `summary.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExploreLegs {
    /// Robot-steps with a default-exploration frontier target.
    pub steps: u64,
    /// Cells new to the robot sensed on those steps.
    pub new_cells: u64,
}

/// Exploration legs per `(map, strategy name)`.
pub type ExploreByTrialGroup = BTreeMap<(String, String), ExploreLegs>;

/// Sums the exploration-leg columns of `summary.csv` per `(map, strategy name)`. `None`
/// when the file has no such columns (a run made before they existed).
///
/// # Errors
/// When the file cannot be read or a value is not a count; the error names the file.
pub fn read_explore_legs(path: &Path) -> anyhow::Result<Option<ExploreByTrialGroup>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    parse_explore_legs(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
}

fn parse_explore_legs(text: &str) -> Result<Option<ExploreByTrialGroup>, String> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| format!("header: {e}"))?.clone();
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(map), Some(strategy), Some(steps), Some(cells)) =
        (col("map"), col("strategy"), col("explore_steps"), col("explore_new_cells"))
    else {
        return Ok(None);
    };
    let mut sums = ExploreByTrialGroup::new();
    for (i, rec) in reader.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| format!("line {line}: {e}"))?;
        let count = |k: usize, name: &str| -> Result<u64, String> {
            let v = rec.get(k).unwrap_or("");
            v.parse().map_err(|_| format!("line {line}: column `{name}`: `{v}` is not a count"))
        };
        let e = sums
            .entry((
                rec.get(map).unwrap_or("").to_string(),
                rec.get(strategy).unwrap_or("").to_string(),
            ))
            .or_default();
        e.steps += count(steps, "explore_steps")?;
        e.new_cells += count(cells, "explore_new_cells")?;
    }
    Ok(Some(sums))
}

/// How many robots of a window (or meeting) pursued it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pursuit {
    /// No robot.
    None,
    /// Some but not all: one robot of a pair.
    Some,
    /// All: both robots of a pair, or the whole team.
    All,
}

impl Pursuit {
    /// The case of `row`.
    pub fn of(row: &WindowRow) -> Pursuit {
        let n = row.pursued.iter().filter(|&&p| p).count();
        if n == 0 {
            Pursuit::None
        } else if n == row.pursued.len() {
            Pursuit::All
        } else {
            Pursuit::Some
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Windows of one pursuit case, by how they ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Outcomes {
    /// Contact made.
    pub met: usize,
    /// Contact not made.
    pub missed: usize,
    /// Still open when the trial ended.
    pub open: usize,
}

impl Outcomes {
    /// All windows of the case.
    pub fn total(&self) -> usize {
        self.met + self.missed + self.open
    }

    /// `met / (met + missed)`: the success rate among settled windows; `None` when none
    /// settled.
    pub fn success_rate(&self) -> Option<f64> {
        let settled = self.met + self.missed;
        (settled > 0).then(|| self.met as f64 / settled as f64)
    }

    fn add(&mut self, s: Settled) {
        match s {
            Settled::Met => self.met += 1,
            Settled::Missed => self.missed += 1,
            Settled::Open => self.open += 1,
        }
    }
}

/// Which rows a [`GroupStats`] summarises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Windows that are not mandatory.
    Unforced,
    /// Mandatory rendezvous (`forced`).
    Forced,
    /// Team meetings.
    Meetings,
}

impl Group {
    /// The three groups in table order.
    pub const ALL: [Group; 3] = [Group::Unforced, Group::Forced, Group::Meetings];

    /// Words for the table.
    pub fn label(self) -> &'static str {
        match self {
            Group::Unforced => "windows",
            Group::Forced => "forced windows",
            Group::Meetings => "meetings",
        }
    }

    fn holds(self, row: &WindowRow) -> bool {
        match self {
            Group::Unforced => row.kind == Kind::Window && !row.forced,
            Group::Forced => row.kind == Kind::Window && row.forced,
            Group::Meetings => row.kind == Kind::Meeting,
        }
    }
}

/// The summary of one group of one strategy's rows on one map.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GroupStats {
    /// Rows in the group.
    pub count: usize,
    /// Outcomes per [`Pursuit`] case: none, some, all.
    pub by_pursuit: [Outcomes; 3],
    /// Median over robots and rows of the known `dist_at_open_m`, metres.
    pub median_dist_at_open_m: Option<f64>,
    /// Robot-steps heading for these windows (`travel_steps`, summed).
    pub travel_steps: u64,
    /// New cells sensed on them (`travel_new_cells`, summed).
    pub travel_new_cells: u64,
    /// Robot-steps waited (`waited_steps`, summed).
    pub waited_steps: u64,
}

impl GroupStats {
    /// Summarises `rows` (any rows; the caller picks the group).
    pub fn of(rows: &[&WindowRow]) -> GroupStats {
        let mut g = GroupStats { count: rows.len(), ..GroupStats::default() };
        let mut dist = Vec::new();
        let sum = |v: &[Option<u64>]| v.iter().map(|x| x.unwrap_or(0)).sum::<u64>();
        for r in rows {
            g.by_pursuit[Pursuit::of(r).index()].add(r.outcome.settled());
            dist.extend(r.dist_at_open_m.iter().flatten().copied());
            g.travel_steps += sum(&r.travel_steps);
            g.travel_new_cells += sum(&r.travel_new_cells);
            g.waited_steps += sum(&r.waited_steps);
        }
        g.median_dist_at_open_m = stats::median(&dist);
        g
    }

    /// Share of the rows in each pursuit case (fractions summing to 1; zeros when empty).
    pub fn pursuit_shares(&self) -> [f64; 3] {
        let n = self.count.max(1) as f64;
        self.by_pursuit.map(|o| o.total() as f64 / n)
    }

    /// New cells per robot-step on the legs towards these windows.
    pub fn new_cells_per_travel_step(&self) -> Option<f64> {
        (self.travel_steps > 0).then(|| self.travel_new_cells as f64 / self.travel_steps as f64)
    }
}

/// The windows and meetings of one strategy on one map.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyWindows {
    /// Trials of the strategy on the map (from `summary.csv`; a trial may have no rows).
    pub trials: usize,
    /// The groups that have rows, in [`Group::ALL`] order.
    pub groups: Vec<(Group, GroupStats)>,
    /// Its ordinary exploration legs, when `summary.csv` has the columns.
    pub explore: Option<ExploreLegs>,
}

impl StrategyWindows {
    /// Every row of every group.
    pub fn rows(&self) -> usize {
        self.groups.iter().map(|(_, g)| g.count).sum()
    }
}

/// Summarises the rows of one strategy on one map (`rows` must be only those), over
/// `trials` trials.
pub fn summarise_strategy(
    rows: &[&WindowRow],
    trials: usize,
    explore: Option<ExploreLegs>,
) -> StrategyWindows {
    let groups = Group::ALL
        .iter()
        .filter_map(|&g| {
            let mine: Vec<&WindowRow> = rows.iter().copied().filter(|r| g.holds(r)).collect();
            (!mine.is_empty()).then(|| (g, GroupStats::of(&mine)))
        })
        .collect();
    StrategyWindows { trials, groups, explore }
}

/// Per trial, with `trials` at least 1 so an empty run shows 0.
fn per_trial(v: f64, trials: usize) -> f64 {
    v / trials.max(1) as f64
}

fn pct0(v: f64) -> String {
    format!("{:.0} %", 100.0 * v)
}

fn ratio2(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |v| format!("{v:.2}"))
}

/// What the columns of [`markdown_table`] mean; printed once above the tables.
pub const TABLE_NOTE: &str = "*Pursued by*: how many of the window's robots went for it (a pair: none / \
    one / both; a meeting: none / some / all of the team). *Met when … pursued*: the share of those \
    windows that ended in contact, among those that closed before the trial ended (*open at end* are \
    left out). *Median distance*: each robot's path distance on its own map to the nearest corridor \
    cell when the window opened (`t_c − δ`), over robots and windows where it was known. *Travel*: \
    robot-steps heading for the window (detour and corridor trip); *exploration*: robot-steps with an \
    ordinary frontier target (— where `summary.csv` has no `explore_steps` column).";

/// The `results.md` table of one map: one row per strategy and group (a strategy without
/// rows on this map gets one row of zeros), with the lookahead budget (`δ × speed`,
/// metres) stated above it. `strategies` pairs each strategy's label with its summary.
pub fn markdown_table(budget_m: Option<f64>, strategies: &[(String, StrategyWindows)]) -> String {
    let mut md = String::new();
    if let Some(b) = budget_m {
        let _ = writeln!(md, "Lookahead budget `δ × speed`: {b:.0} m.\n");
    }
    let _ = writeln!(
        md,
        "| strategy | kind | count | per trial | pursued by none / some / all | met when none / some / all pursued | open at end | median distance to the corridor at opening | robot-steps per trial: travel / waiting | new cells per robot-step: window travel / exploration |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (label, s) in strategies {
        let explore =
            s.explore.and_then(|e| (e.steps > 0).then(|| e.new_cells as f64 / e.steps as f64));
        if s.groups.is_empty() {
            let _ = writeln!(
                md,
                "| {label} | windows | 0 | 0.0 | — | — | 0 | — | 0 / 0 | — / {} |",
                ratio2(explore)
            );
        }
        for (group, g) in &s.groups {
            let shares = g.pursuit_shares().map(pct0).join(" / ");
            let rates =
                g.by_pursuit.map(|o| o.success_rate().map_or("—".to_string(), pct0)).join(" / ");
            let open: usize = g.by_pursuit.iter().map(|o| o.open).sum();
            let _ = writeln!(
                md,
                "| {label} | {} | {} | {:.1} | {shares} | {rates} | {open} | {} | {:.0} / {:.0} | {} / {} |",
                group.label(),
                g.count,
                per_trial(g.count as f64, s.trials),
                g.median_dist_at_open_m.map_or("—".to_string(), |d| format!("{d:.0} m")),
                per_trial(g.travel_steps as f64, s.trials),
                per_trial(g.waited_steps as f64, s.trials),
                ratio2(g.new_cells_per_travel_step()),
                ratio2(explore),
            );
        }
    }
    md
}

/// Windows per trial of one strategy and one kind (windows, or meetings) for the figure:
/// `[pursuit case][met, missed, open]`.
pub fn figure_counts(s: &StrategyWindows, meetings: bool) -> Option<[[f64; 3]; 3]> {
    let mut out = [[0.0; 3]; 3];
    let mut any = false;
    for (group, g) in &s.groups {
        if (*group == Group::Meetings) != meetings {
            continue;
        }
        any = true;
        for (k, o) in g.by_pursuit.iter().enumerate() {
            out[k][0] += per_trial(o.met as f64, s.trials);
            out[k][1] += per_trial(o.missed as f64, s.trials);
            out[k][2] += per_trial(o.open as f64, s.trials);
        }
    }
    any.then_some(out)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A synthetic `windows.csv` in the agreed schema: two MACE trials on `maze` (seed 0:
    /// an unforced window both pursued and met, one only robot 2 pursued and missed, a
    /// forced window met; seed 1: a window met by chance, one open at the end), and one
    /// Rendezvous meeting on seed 0 held with all three robots, one timed out with two.
    pub(crate) const FIXTURE: &str = "\
map,strategy,seed,kind,robots,scheduled_step,t_c,forced,corridor_cells,corridor_x_m,corridor_y_m,dist_at_open_m,pursued,why_not,arrived_step,waited_steps,travel_steps,travel_new_cells,outcome,closed_step
maze,mace,0,window,0;1,10,460,false,6,12.5,40,30;50,true;true,;,400;410,5;0,20;30,4;2,met_both_pursuing,420
maze,mace,0,window,0;2,12,462,false,4,80,7.5,100;,false;true,no_route;,;470,;20,0;15,0;0,missed,482
maze,mace,0,window,0;2,482,932,true,4,80,7.5,40;60,true;true,;,900;910,10;0,40;50,10;0,met_both_pursuing,912
maze,mace,1,window,1;2,30,480,false,0,,,;,false;false,no_corridor;no_corridor,;,;,;,;,met_by_chance,100
maze,mace,1,window,0;1,120,570,false,3,5,5,20;10,false;false,not_replanning;other_window,;,;,;,;,open_at_end,300
maze,rendezvous,0,meeting,0;1;2,0,450,false,1,50,50,10;20;30,true;true;true,;;,440;445;450,10;5;0,10;20;30,1;2;3,met,450
maze,rendezvous,0,meeting,0;1;2,450,900,false,1,50,50,10;20;30,true;false;true,;other_window;,890;;,80;;0,10;0;30,0;0;0,timed_out,980
";

    #[test]
    fn the_fixture_parses_with_every_field() {
        let rows = parse_windows(FIXTURE).unwrap();
        assert_eq!(rows.len(), 7);
        let r = &rows[1];
        assert_eq!((r.map.as_str(), r.strategy.as_str(), r.seed), ("maze", "mace", 0));
        assert_eq!(
            (r.kind, r.robots.clone(), r.scheduled_step, r.t_c),
            (Kind::Window, vec![0, 2], 12, 462)
        );
        assert_eq!((r.forced, r.corridor_cells, r.corridor_m), (false, 4, Some((80.0, 7.5))));
        assert_eq!(r.dist_at_open_m, vec![Some(100.0), None]);
        assert_eq!(r.pursued, vec![false, true]);
        assert_eq!(r.why_not, vec![Some("no_route".to_string()), None]);
        assert_eq!(r.arrived_step, vec![None, Some(470)]);
        assert_eq!(r.waited_steps, vec![None, Some(20)]);
        assert_eq!((r.outcome, r.closed_step), (Outcome::Missed, 482));
        assert_eq!(rows[3].corridor_m, None);
        assert_eq!(rows[6].robots, vec![0, 1, 2]);
        assert_eq!(rows[6].outcome.settled(), Settled::Missed);
    }

    #[test]
    fn schema_errors_name_the_line_and_column() {
        let header = FIXTURE.lines().next().unwrap();
        let row = FIXTURE.lines().nth(1).unwrap();
        let bad = format!("{header}\n{row}\n{}\n", row.replace("true;true", "true;yes"));
        let e = parse_windows(&bad).unwrap_err();
        assert!(e.contains("line 3") && e.contains("pursued") && e.contains("yes"), "{e}");
        let short = format!("{header}\n{}\n", row.replace("30;50", "30"));
        let e = parse_windows(&short).unwrap_err();
        assert!(e.contains("dist_at_open_m") && e.contains("1 values for 2 robots"), "{e}");
        let e = parse_windows(&format!(
            "{header}\n{}\n",
            row.replace("met_both_pursuing", "met_twice")
        ))
        .unwrap_err();
        assert!(e.contains("outcome"), "{e}");
        let e = parse_windows("map,strategy\nmaze,mace\n").unwrap_err();
        assert!(e.contains("no column `seed`"), "{e}");
    }

    fn summary(strategy: &str, trials: usize) -> StrategyWindows {
        let rows = parse_windows(FIXTURE).unwrap();
        let mine: Vec<&WindowRow> = rows.iter().filter(|r| r.strategy == strategy).collect();
        summarise_strategy(&mine, trials, Some(ExploreLegs { steps: 400, new_cells: 1000 }))
    }

    #[test]
    fn one_strategy_summarised_by_hand() {
        let s = summary("mace", 2);
        let groups: Vec<Group> = s.groups.iter().map(|(g, _)| *g).collect();
        assert_eq!(groups, [Group::Unforced, Group::Forced]);
        let (_, unforced) = &s.groups[0];
        // 4 unforced windows: none pursued 2 (chance meeting, open at end), one pursued 1
        // (missed), both pursued 1 (met).
        assert_eq!(unforced.count, 4);
        assert_eq!(unforced.by_pursuit[0], Outcomes { met: 1, missed: 0, open: 1 });
        assert_eq!(unforced.by_pursuit[1], Outcomes { met: 0, missed: 1, open: 0 });
        assert_eq!(unforced.by_pursuit[2], Outcomes { met: 1, missed: 0, open: 0 });
        assert_eq!(unforced.pursuit_shares(), [0.5, 0.25, 0.25]);
        // Success among settled windows: the open one is left out.
        assert_eq!(unforced.by_pursuit[0].success_rate(), Some(1.0));
        // Known distances 30, 50, 100, 20, 10 → median 30.
        assert_eq!(unforced.median_dist_at_open_m, Some(30.0));
        // Travel 20 + 30 + 0 + 15 = 65 steps, new cells 6, waiting 5 + 20 = 25.
        assert_eq!(
            (unforced.travel_steps, unforced.travel_new_cells, unforced.waited_steps),
            (65, 6, 25)
        );
        let (_, forced) = &s.groups[1];
        assert_eq!((forced.count, forced.median_dist_at_open_m), (1, Some(50.0)));

        let r = summary("rendezvous", 1);
        assert_eq!(r.groups.len(), 1);
        let (g, m) = &r.groups[0];
        assert_eq!(*g, Group::Meetings);
        assert_eq!(m.by_pursuit[2], Outcomes { met: 1, missed: 0, open: 0 }, "all three went");
        assert_eq!(m.by_pursuit[1], Outcomes { met: 0, missed: 1, open: 0 }, "two of three");
        assert_eq!(figure_counts(&r, true).unwrap()[2], [1.0, 0.0, 0.0]);
        assert!(figure_counts(&r, false).is_none());
        // Windows per trial for the figure: both-pursued met 1 unforced + 1 forced over 2 trials.
        assert_eq!(figure_counts(&s, false).unwrap()[2], [1.0, 0.0, 0.0]);
    }

    #[test]
    fn markdown_rows_carry_the_numbers() {
        let md = markdown_table(Some(68.0), &[("MACE".to_string(), summary("mace", 2))]);
        assert!(md.starts_with("Lookahead budget `δ × speed`: 68 m."), "{md}");
        let row = md.lines().find(|l| l.starts_with("| MACE | windows | 4 |")).expect(&md);
        // 2 per trial; shares 50 / 25 / 25; met 100 / 0 / 100; 1 open; median 30 m;
        // new cells per travel step 6 / 65 = 0.09 against 1000 / 400 = 2.50 exploring.
        for want in
            ["| 2.0 |", "50 % / 25 % / 25 %", "100 % / 0 % / 100 %", "| 1 |", "30 m", "0.09 / 2.50"]
        {
            assert!(row.contains(want), "{want} missing in {row}");
        }
        assert!(md.contains("| MACE | forced windows | 1 |"), "{md}");
        // A strategy without rows on a map still gets a row.
        let none = summarise_strategy(&[], 3, None);
        let md = markdown_table(None, &[("MACE".to_string(), none)]);
        assert!(md.contains("| MACE | windows | 0 | 0.0 |"), "{md}");
    }

    #[test]
    fn exploration_legs_come_from_summary_columns_when_present() {
        let with = "map,strategy,seed,explore_steps,explore_new_cells\nmaze,mace,0,10,30\nmaze,mace,1,5,0\nmaze,opportunistic,0,7,7\n";
        let sums = parse_explore_legs(with).unwrap().unwrap();
        assert_eq!(sums[&("maze".into(), "mace".into())], ExploreLegs { steps: 15, new_cells: 30 });
        assert_eq!(sums.len(), 2);
        assert_eq!(parse_explore_legs("map,strategy,seed\nmaze,mace,0\n").unwrap(), None);
        assert!(
            parse_explore_legs("map,strategy,explore_steps,explore_new_cells\nmaze,mace,x,1\n")
                .unwrap_err()
                .contains("explore_steps")
        );
    }
}
