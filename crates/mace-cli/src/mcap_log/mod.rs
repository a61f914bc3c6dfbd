//! Foxglove-ready MCAP trial logs: [`TrialLog`] writes one trial's truth map, beliefs,
//! scene, transforms, events and coverage metrics as JSON messages with JSON Schemas, in
//! zstd-compressed chunks, with a summary and indexes so viewers can seek.
//!
//! Topics (see `docs/foxglove.md` for what each shows and how to open a log):
//!
//! | topic               | schema                     | written                          |
//! |---------------------|----------------------------|----------------------------------|
//! | `/map/truth`        | `foxglove.Grid`            | once, at step 0                  |
//! | `/robot_<k>/belief` | `foxglove.Grid`            | when the caller asks             |
//! | `/scene`            | `foxglove.SceneUpdate`     | with every [`TrialLog::scene`]   |
//! | `/robot_<k>/plan`   | `foxglove.SceneUpdate`     | by [`TrialLog::scene`] when robot `k`'s path or target changed |
//! | `/robot_<k>/frontiers` | `foxglove.SceneUpdate`  | by [`TrialLog::scene`] when robot `k`'s frontiers or regions changed |
//! | `/corridors`        | `foxglove.SceneUpdate`     | by [`TrialLog::scene`] when the corridors changed |
//! | `/tf`               | `foxglove.FrameTransforms` | with every [`TrialLog::scene`]   |
//! | `/events`           | `foxglove.Log`             | per event                        |
//! | `/metrics`          | `mace.Metrics`             | per step the caller reports      |
//!
//! Time is simulated: the log time, the publish time and every `timestamp` field of a
//! message written for step `s` are `s × step_duration_s`. The writer knows nothing of the
//! simulation; callers hand it plain grids and [`SceneFrame`]s. It does not decide how often
//! beliefs are written, which is the caller's trade between file size and detail. It does
//! leave out plan, frontier and corridor messages that would repeat the topic's previous
//! one: paths, frontiers, regions and corridors are most of a scene's bytes and change only
//! when a robot replans or a window is scheduled, while robots move every step (and paths
//! change about twice as often as frontiers, hence their separate topics). These topics,
//! and the grid topics (`/map/truth`, the beliefs), are added to the file with their first
//! message, so a log that never writes them (a summary log) does not list them.

mod messages;
mod schemas;
#[cfg(test)]
mod tests;

pub use messages::{CorridorDraw, EventLevel, MetricsFrame, PlanDraw, RobotDraw, SceneFrame};

use anyhow::{Context as _, ensure};
use mace_core::{BeliefGrid, TruthGrid};
use messages::{GridEncoder, LogMsg, MetricsMsg, SceneStyle, Time};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

/// Topic of the ground-truth grid.
pub const TOPIC_TRUTH: &str = "/map/truth";
/// Topic of the scene's moving part: robots and links.
pub const TOPIC_SCENE: &str = "/scene";
/// Topic of the communication corridors.
pub const TOPIC_CORRIDORS: &str = "/corridors";
/// Topic of transforms.
pub const TOPIC_TF: &str = "/tf";
/// Topic of event lines.
pub const TOPIC_EVENTS: &str = "/events";
/// Topic of coverage metrics.
pub const TOPIC_METRICS: &str = "/metrics";

/// Topic of robot `k`'s belief grid.
pub fn belief_topic(k: usize) -> String {
    format!("/robot_{k}/belief")
}

/// Topic of robot `k`'s plan: path and target.
pub fn plan_topic(k: usize) -> String {
    format!("/robot_{k}/plan")
}

/// Topic of the frontiers and regions robot `k` knows.
pub fn frontiers_topic(k: usize) -> String {
    format!("/robot_{k}/frontiers")
}

/// A scene topic written only when its content changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum SlowTopic {
    /// `/robot_<k>/plan`.
    Plan(usize),
    /// `/robot_<k>/frontiers`.
    Frontiers(usize),
    /// `/corridors`.
    Corridors,
}

impl SlowTopic {
    fn name(self) -> String {
        match self {
            SlowTopic::Plan(k) => plan_topic(k),
            SlowTopic::Frontiers(k) => frontiers_topic(k),
            SlowTopic::Corridors => TOPIC_CORRIDORS.to_owned(),
        }
    }
}

/// Message encoding of every channel (MCAP well-known value).
const MESSAGE_ENCODING: &str = "json";

/// How a [`TrialLog`] is written.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialLogOptions {
    /// Simulated seconds per step; message times are `step × step_duration_s`. Default 1.0.
    pub step_duration_s: f64,
    /// Edge of one map cell, metres; scene markers are sized in cells. Default 1.0.
    pub cell_size_m: f64,
    /// Uncompressed size, bytes, at which a chunk is closed. Default 4 MiB: large enough
    /// that consecutive beliefs of one robot share a chunk (zstd then stores mostly the
    /// cells that changed), small enough that a viewer seeking loads little.
    pub chunk_size_bytes: u64,
    /// zstd level, 1 (fast) to 19 (small); 0 is zstd's default (3). Default 0.
    pub zstd_level: u32,
}

impl Default for TrialLogOptions {
    fn default() -> Self {
        Self { step_duration_s: 1.0, cell_size_m: 1.0, chunk_size_bytes: 4 << 20, zstd_level: 0 }
    }
}

/// Channel ids of one log.
#[derive(Debug)]
struct Channels {
    /// The grid topics' channels, each added with its first message, and their schema,
    /// added with the first of them: a log without grids (`--log summary`) lists neither.
    truth: Option<u16>,
    beliefs: Vec<Option<u16>>,
    grid_schema: Option<u16>,
    scene: u16,
    /// The channels of the slow scene topics, each added with its first message.
    slow: BTreeMap<SlowTopic, u16>,
    /// Schema id of `foxglove.SceneUpdate`, for adding those.
    scene_schema: u16,
    tf: u16,
    events: u16,
    metrics: u16,
}

/// One trial's MCAP log, written message by message, finished with [`TrialLog::finish`].
///
/// Every method that writes names the log (its file name) and the topic in its error.
/// Writing allocates little: each grid topic has its own encoder, whose buffer is the
/// message (a robot's belief is encoded against its previous one, see `GridEncoder`), and
/// every other message is serialised into one reused buffer before the MCAP writer copies
/// it into its chunk.
pub struct TrialLog<W: Write + Seek> {
    writer: mcap::Writer<W>,
    /// Names the log in errors, usually its path.
    label: String,
    step_ns: u64,
    channels: Channels,
    /// Next sequence number, by channel id.
    sequences: BTreeMap<u16, u32>,
    /// One encoder per belief topic, by robot: each keeps its robot's previous belief.
    beliefs: Vec<GridEncoder>,
    json: Vec<u8>,
    style: SceneStyle,
    /// What each robot's plan and frontier topics show now (nothing before their first
    /// message).
    plans_shown: Vec<PlanDraw>,
    /// What `/corridors` shows now.
    corridors_shown: Vec<CorridorDraw>,
}

impl<W: Write + Seek> std::fmt::Debug for TrialLog<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TrialLog")
            .field("label", &self.label)
            .field("step_ns", &self.step_ns)
            .field("channels", &self.channels)
            .finish_non_exhaustive()
    }
}

impl TrialLog<BufWriter<File>> {
    /// Creates (or truncates) the file at `path` and starts a log for `robot_count` robots.
    ///
    /// # Errors
    /// When the file cannot be created or the options are invalid; the error names `path`.
    pub fn create(
        path: &Path,
        robot_count: usize,
        options: &TrialLogOptions,
    ) -> anyhow::Result<Self> {
        let file =
            File::create(path).with_context(|| format!("{}: cannot create", path.display()))?;
        Self::new(BufWriter::new(file), path.display().to_string(), robot_count, options)
    }
}

impl<W: Write + Seek> TrialLog<W> {
    /// Starts a log on `sink` for `robot_count` robots; `label` names it in errors.
    ///
    /// # Errors
    /// When the options are invalid (non-positive step duration or cell size) or the MCAP
    /// header, schemas or channels cannot be written.
    pub fn new(
        sink: W,
        label: String,
        robot_count: usize,
        options: &TrialLogOptions,
    ) -> anyhow::Result<Self> {
        let step_ns = (options.step_duration_s * 1e9).round();
        ensure!(
            (1.0..=1e15).contains(&step_ns),
            "{label}: step duration {} s must lie between 1 ns and 1e6 s",
            options.step_duration_s
        );
        ensure!(
            options.cell_size_m.is_finite() && options.cell_size_m > 0.0,
            "{label}: cell size {} m must be positive and finite",
            options.cell_size_m
        );
        let write_options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(options.zstd_level)
            // One thread per log: trials already run in parallel, and single-threaded zstd
            // gives the same bytes on every machine.
            .compression_threads(0)
            .chunk_size(Some(options.chunk_size_bytes.max(1)))
            .library(concat!("mace ", env!("CARGO_PKG_VERSION")));
        let mut writer = write_options
            .create(sink)
            .with_context(|| format!("{label}: cannot start the MCAP file"))?;

        let no_metadata = BTreeMap::new();
        let mut schema = |name: &str| -> anyhow::Result<u16> {
            let text = schemas::schema_text(name)
                .with_context(|| format!("{label}: no schema text for {name}"))?;
            writer
                .add_schema(name, schemas::SCHEMA_ENCODING, text.as_bytes())
                .with_context(|| format!("{label}: cannot write schema {name}"))
        };
        let scene = schema(schemas::SCENE_UPDATE)?;
        let tf = schema(schemas::FRAME_TRANSFORMS)?;
        let log = schema(schemas::LOG)?;
        let metrics = schema(schemas::METRICS)?;
        let mut channel = |schema_id: u16, topic: &str| -> anyhow::Result<u16> {
            writer
                .add_channel(schema_id, topic, MESSAGE_ENCODING, &no_metadata)
                .with_context(|| format!("{label}: cannot write channel {topic}"))
        };
        let channels = Channels {
            truth: None,
            beliefs: vec![None; robot_count],
            grid_schema: None,
            scene: channel(scene, TOPIC_SCENE)?,
            slow: BTreeMap::new(),
            scene_schema: scene,
            tf: channel(tf, TOPIC_TF)?,
            events: channel(log, TOPIC_EVENTS)?,
            metrics: channel(metrics, TOPIC_METRICS)?,
        };
        Ok(Self {
            writer,
            label,
            step_ns: step_ns as u64,
            channels,
            sequences: BTreeMap::new(),
            beliefs: (0..robot_count).map(|_| GridEncoder::default()).collect(),
            json: Vec::new(),
            style: SceneStyle { cell_m: options.cell_size_m },
            plans_shown: vec![PlanDraw::default(); robot_count],
            corridors_shown: Vec::new(),
        })
    }

    /// Adds the channel of the grid topic `topic` (and the grid schema before the first).
    fn add_grid_channel(&mut self, topic: &str) -> anyhow::Result<u16> {
        let label = &self.label;
        let schema = match self.channels.grid_schema {
            Some(id) => id,
            None => {
                let text = schemas::schema_text(schemas::GRID)
                    .with_context(|| format!("{label}: no schema text for {}", schemas::GRID))?;
                let id = self
                    .writer
                    .add_schema(schemas::GRID, schemas::SCHEMA_ENCODING, text.as_bytes())
                    .with_context(|| format!("{label}: cannot write schema {}", schemas::GRID))?;
                self.channels.grid_schema = Some(id);
                id
            }
        };
        self.writer
            .add_channel(schema, topic, MESSAGE_ENCODING, &BTreeMap::new())
            .with_context(|| format!("{label}: cannot write channel {topic}"))
    }

    /// Log time of `step`, nanoseconds.
    pub fn time_ns(&self, step: u64) -> u64 {
        step.saturating_mul(self.step_ns)
    }

    /// Writes the true map on `/map/truth` (once, at step 0, in practice).
    ///
    /// # Errors
    /// When the message cannot be written.
    pub fn truth(&mut self, step: u64, truth: &TruthGrid) -> anyhow::Result<()> {
        let channel = match self.channels.truth {
            Some(c) => c,
            None => {
                let c = self.add_grid_channel(TOPIC_TRUTH)?;
                self.channels.truth = Some(c);
                c
            }
        };
        let time_ns = self.time_ns(step);
        let mut encoder = GridEncoder::default();
        encoder
            .truth_json(truth, Time::from_ns(time_ns))
            .and_then(|json| {
                write_message(&mut self.writer, &mut self.sequences, channel, time_ns, json)
            })
            .with_context(|| format!("{}: writing {TOPIC_TRUTH} at step {step}", self.label))
    }

    /// Writes robot `robot`'s belief on `/robot_<robot>/belief`.
    ///
    /// # Errors
    /// When `robot` is not below the robot count given at creation, or on a write failure.
    ///
    /// # Complexity
    /// `O(cells)`: the cells are mapped and compared with this robot's previous belief, and
    /// only the blocks that differ are base64-encoded again; zstd then compresses the
    /// message with its chunk (consecutive beliefs of a robot cost it little).
    pub fn belief(&mut self, step: u64, robot: usize, belief: &BeliefGrid) -> anyhow::Result<()> {
        let label = &self.label;
        let Some(&known) = self.channels.beliefs.get(robot) else {
            anyhow::bail!(
                "{label}: robot {robot} has no belief channel (the log was created for {} robots)",
                self.channels.beliefs.len()
            );
        };
        let channel = match known {
            Some(c) => c,
            None => {
                let c = self.add_grid_channel(&belief_topic(robot))?;
                self.channels.beliefs[robot] = Some(c);
                c
            }
        };
        let time_ns = self.time_ns(step);
        // The encoder's own buffer is the message: it goes to the MCAP writer uncopied.
        self.beliefs[robot]
            .belief_json(belief, Time::from_ns(time_ns))
            .and_then(|json| {
                write_message(&mut self.writer, &mut self.sequences, channel, time_ns, json)
            })
            .with_context(|| {
                format!("{}: writing {} at step {step}", self.label, belief_topic(robot))
            })
    }

    /// Writes `/scene` for `frame` and `/tf` with each robot's frame, then, for each robot,
    /// `/robot_<k>/plan` when its path or target and `/robot_<k>/frontiers` when its
    /// frontiers or regions differ from what that topic shows, and `/corridors` when the
    /// corridors differ from what it shows. Before a topic's first message it shows
    /// nothing, so empty plans are never written; a robot missing from `frame` keeps its
    /// plan on screen.
    ///
    /// # Errors
    /// When a link or corridor names a robot that is not in the frame, when a robot id is
    /// not below the robot count given at creation, or on a write failure.
    ///
    /// # Complexity
    /// `O(robots · (robots + links) + plan points)`: plans are compared point by point,
    /// and formatted only when they changed.
    pub fn scene(&mut self, step: u64, frame: &SceneFrame) -> anyhow::Result<()> {
        let time = Time::from_ns(self.time_ns(step));
        let result = (|| -> anyhow::Result<()> {
            let robots = self.plans_shown.len();
            if let Some(r) = frame.robots.iter().find(|r| r.id >= robots) {
                anyhow::bail!(
                    "robot {} has no plan channel (the log was created for {robots} robots)",
                    r.id
                );
            }
            let update = messages::scene_update(frame, time, &self.style)?;
            self.json.clear();
            messages::write_json(&mut self.json, &update)?;
            self.emit(self.channels.scene, step)?;
            self.json.clear();
            messages::write_json(&mut self.json, &messages::frame_transforms(frame, time))?;
            self.emit(self.channels.tf, step)?;
            for robot in &frame.robots {
                let (shown, plan) = (&self.plans_shown[robot.id], &robot.plan);
                let route = shown.path_m != plan.path_m || shown.target_m != plan.target_m;
                let known =
                    shown.frontiers_m != plan.frontiers_m || shown.regions_m != plan.regions_m;
                if route {
                    let update = messages::plan_update(robot, time, &self.style);
                    self.write_slow(SlowTopic::Plan(robot.id), &update, step)?;
                }
                if known {
                    let update = messages::frontiers_update(robot, time, &self.style);
                    self.write_slow(SlowTopic::Frontiers(robot.id), &update, step)?;
                }
                if route || known {
                    self.plans_shown[robot.id].clone_from(plan);
                }
            }
            if self.corridors_shown != frame.corridors {
                let update = messages::corridors_update(&frame.corridors, time, &self.style);
                self.write_slow(SlowTopic::Corridors, &update, step)?;
                self.corridors_shown.clone_from(&frame.corridors);
            }
            Ok(())
        })();
        result.with_context(|| format!("{}: writing {TOPIC_SCENE} at step {step}", self.label))
    }

    /// Writes `update` on the slow scene topic `topic`, adding its channel the first time.
    fn write_slow(
        &mut self,
        topic: SlowTopic,
        update: &messages::SceneUpdate,
        step: u64,
    ) -> anyhow::Result<()> {
        let channel = match self.channels.slow.get(&topic) {
            Some(&channel) => channel,
            None => {
                let name = topic.name();
                let channel = self
                    .writer
                    .add_channel(
                        self.channels.scene_schema,
                        &name,
                        MESSAGE_ENCODING,
                        &BTreeMap::new(),
                    )
                    .with_context(|| format!("cannot write channel {name}"))?;
                self.channels.slow.insert(topic, channel);
                channel
            }
        };
        self.json.clear();
        messages::write_json(&mut self.json, update)?;
        self.emit(channel, step)
    }

    /// Writes one `/events` line, e.g. `link up 0-1` or `window missed 0-2 (missed=3)`.
    ///
    /// # Errors
    /// When the message cannot be written.
    pub fn event(&mut self, step: u64, level: EventLevel, text: &str) -> anyhow::Result<()> {
        let time = Time::from_ns(self.time_ns(step));
        self.json.clear();
        messages::write_json(&mut self.json, &LogMsg::new(time, level, text))
            .map_err(anyhow::Error::from)
            .and_then(|()| self.emit(self.channels.events, step))
            .with_context(|| format!("{}: writing {TOPIC_EVENTS} at step {step}", self.label))
    }

    /// Writes the coverage metrics of `step` on `/metrics`.
    ///
    /// # Errors
    /// When a coverage value is not a fraction in [0, 1], or on a write failure.
    pub fn metrics(&mut self, step: u64, frame: &MetricsFrame<'_>) -> anyhow::Result<()> {
        let time = Time::from_ns(self.time_ns(step));
        let fractions = [frame.global_coverage, frame.shared_coverage];
        let result = if let Some(bad) =
            fractions.iter().chain(frame.robot_coverage).find(|c| !(0.0..=1.0).contains(*c))
        {
            Err(anyhow::anyhow!("coverage {bad} is not a fraction in [0, 1]"))
        } else {
            self.json.clear();
            messages::write_json(&mut self.json, &MetricsMsg::new(time, step, frame))
                .map_err(anyhow::Error::from)
                .and_then(|()| self.emit(self.channels.metrics, step))
        };
        result.with_context(|| format!("{}: writing {TOPIC_METRICS} at step {step}", self.label))
    }

    /// Writes an MCAP metadata record (e.g. `trial` → map, strategy, seed), which Foxglove
    /// lists under the file's metadata.
    ///
    /// # Errors
    /// When the record cannot be written.
    pub fn metadata(
        &mut self,
        name: &str,
        entries: BTreeMap<String, String>,
    ) -> anyhow::Result<()> {
        let record = mcap::records::Metadata { name: name.to_owned(), metadata: entries };
        self.writer
            .write_metadata(&record)
            .with_context(|| format!("{}: writing metadata {name}", self.label))
    }

    /// Writes the summary section (schemas, channels, statistics, chunk and message
    /// indexes) and the footer, flushes, and hands back the sink.
    ///
    /// # Errors
    /// When the summary cannot be written or the sink cannot be flushed.
    pub fn finish(mut self) -> anyhow::Result<W> {
        self.writer
            .finish()
            .with_context(|| format!("{}: cannot finish the MCAP file", self.label))?;
        let mut sink = self.writer.into_inner();
        sink.flush().with_context(|| format!("{}: cannot flush", self.label))?;
        Ok(sink)
    }

    /// Writes the serialised message in `self.json` on `channel` at `step`.
    fn emit(&mut self, channel: u16, step: u64) -> anyhow::Result<()> {
        let time_ns = self.time_ns(step);
        write_message(&mut self.writer, &mut self.sequences, channel, time_ns, &self.json)
    }
}

/// Writes the message `json` on `channel` at `time_ns`, numbering it from `sequences`.
fn write_message<W: Write + Seek>(
    writer: &mut mcap::Writer<W>,
    sequences: &mut BTreeMap<u16, u32>,
    channel: u16,
    time_ns: u64,
    json: &[u8],
) -> anyhow::Result<()> {
    let sequence = sequences.entry(channel).or_insert(0);
    let header = mcap::records::MessageHeader {
        channel_id: channel,
        sequence: *sequence,
        log_time: time_ns,
        publish_time: time_ns,
    };
    *sequence = sequence.wrapping_add(1);
    writer.write_to_known_channel(&header, json)?;
    Ok(())
}
