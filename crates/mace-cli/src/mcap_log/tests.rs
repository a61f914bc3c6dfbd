//! Tests of whole trial logs: written to memory or a temp file, read back with CRC checks,
//! their channels checked, and every message validated against Foxglove's published JSON
//! Schemas in `../shared/foxglove-schemas/` (skipped with a printed reason when that folder
//! is absent, unless `MACE_REQUIRE_SHARED=1`) and against the schema embedded in the file.
//!
//! The maze-sized measurement (`maze_sized_trial_stays_under_20_mb`) is `#[ignore]`d because
//! it is a release-build measurement; run it with
//! `cargo test --release -p mace-cli maze_sized -- --ignored --nocapture`.

use super::*;
use mace_core::{Belief, Cell, GridGeometry, Truth};
use mcap::read::Options as ReadOptions;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use rand::Rng as _;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng as _;
use serde_json::{Value, json};
use std::collections::BTreeSet;
use std::io::{Cursor, Read as _};
use std::path::PathBuf;
use std::time::Instant;

/// `<repo root>/../shared/foxglove-schemas`, or `None` after printing why.
fn official_schemas() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/foxglove-schemas");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("MACE_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("MACE_REQUIRE_SHARED=1 but {} is not a directory", dir.display());
    }
    println!("skipped: {} is absent (set MACE_REQUIRE_SHARED=1 to fail instead)", dir.display());
    None
}

fn load_official(dir: &Path, schema_name: &str) -> Value {
    let file = schema_name.strip_prefix("foxglove.").expect("a foxglove schema");
    let path = dir.join(format!("{file}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A copy of `schema` in which every object with listed properties admits no others, so a
/// misspelt field fails validation instead of being ignored.
fn closed(schema: &Value) -> Value {
    match schema {
        Value::Object(map) => {
            let mut out: serde_json::Map<String, Value> =
                map.iter().map(|(k, v)| (k.clone(), closed(v))).collect();
            if map.contains_key("properties") {
                out.insert("additionalProperties".into(), json!(false));
            }
            Value::Object(out)
        }
        Value::Array(items) => Value::Array(items.iter().map(closed).collect()),
        other => other.clone(),
    }
}

/// The parts of a schema that decide which messages it accepts (names, types, bounds,
/// enums, required lists, byte encodings), without descriptions and key order.
fn shape(schema: &Value) -> Value {
    let Value::Object(map) = schema else { return schema.clone() };
    let mut out = serde_json::Map::new();
    for (key, value) in map {
        let kept = match key.as_str() {
            "type" | "title" | "contentEncoding" | "minimum" | "maximum" | "const" => value.clone(),
            "required" => {
                let names: BTreeSet<String> = value
                    .as_array()
                    .expect("required is a list")
                    .iter()
                    .map(|v| v.as_str().expect("names").to_owned())
                    .collect();
                json!(names)
            }
            "properties" => Value::Object(
                value
                    .as_object()
                    .expect("properties is an object")
                    .iter()
                    .map(|(k, v)| (k.clone(), shape(v)))
                    .collect(),
            ),
            "items" => shape(value),
            "oneOf" => Value::Array(value.as_array().expect("list").iter().map(shape).collect()),
            _ => continue,
        };
        out.insert(key.clone(), kept);
    }
    Value::Object(out)
}

/// A log's messages, decoded: (topic, schema name, schema text, log time, JSON).
struct Decoded {
    topic: String,
    schema_name: String,
    schema_text: String,
    message_encoding: String,
    schema_encoding: String,
    log_time: u64,
    publish_time: u64,
    json: Value,
}

/// Reads every message with chunk CRC checks on.
fn read_messages(bytes: &[u8]) -> Vec<Decoded> {
    let stream =
        mcap::MessageStream::new_with_options(bytes, ReadOptions::ValidateChunkCrcs.into())
            .expect("a readable MCAP");
    stream
        .map(|m| {
            let m = m.expect("message reads with CRC checks");
            let schema = m.channel.schema.as_ref().expect("every channel has a schema");
            Decoded {
                topic: m.channel.topic.clone(),
                schema_name: schema.name.clone(),
                schema_text: String::from_utf8(schema.data.to_vec()).expect("UTF-8 schema"),
                message_encoding: m.channel.message_encoding.clone(),
                schema_encoding: schema.encoding.clone(),
                log_time: m.log_time,
                publish_time: m.publish_time,
                json: serde_json::from_slice(&m.data).expect("JSON message"),
            }
        })
        .collect()
}

/// Walks every record with chunk, data-section and summary-section CRC checks on.
fn check_all_crcs(bytes: &[u8]) -> mcap::McapResult<usize> {
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true),
    );
    let mut cursor = Cursor::new(bytes);
    let mut records = 0;
    while let Some(event) = reader.next_event() {
        match event? {
            LinearReadEvent::ReadRequest(n) => {
                let read = cursor.read(reader.insert(n))?;
                reader.notify_read(read);
            }
            LinearReadEvent::Record { .. } => records += 1,
        }
    }
    Ok(records)
}

const STEP_S: f64 = 0.5;

fn small_truth() -> TruthGrid {
    let geom = GridGeometry::new(20, 15, 0.5, [-3.0, 1.0]).unwrap();
    let mut truth = TruthGrid::filled(geom, Truth::Free);
    for y in 0..15 {
        truth.set(geom.idx(Cell::new(10, y)), Truth::Occupied);
    }
    truth
}

/// A short two-robot log touching every topic.
fn small_log() -> Vec<u8> {
    let truth = small_truth();
    let geom = *truth.geometry();
    let options =
        TrialLogOptions { step_duration_s: STEP_S, cell_size_m: 0.5, ..Default::default() };
    let mut log = TrialLog::new(Cursor::new(Vec::new()), "small.mcap".into(), 2, &options).unwrap();
    log.metadata("trial", BTreeMap::from([("seed".to_owned(), "7".to_owned())])).unwrap();
    log.truth(0, &truth).unwrap();
    let mut beliefs = [BeliefGrid::unknown(geom), BeliefGrid::unknown(geom)];
    for step in 0..6u64 {
        for (k, belief) in beliefs.iter_mut().enumerate() {
            let idx = geom.idx(Cell::new(2 + step as i32 + 10 * k as i32 % 20, 3));
            belief.set(idx, Belief::Free);
            if step % 3 == 0 {
                log.belief(step, k, belief).unwrap();
            }
        }
        let c = |x: i32, y: i32| geom.cell_center_m(Cell::new(x, y));
        // Robot 0 replans at step 3, robot 1 learns a region at step 4, and at step 5 every
        // plan and the corridor are gone.
        let start_x = if step < 3 { 2 } else { 5 };
        let mut frame = SceneFrame {
            robots: vec![
                RobotDraw {
                    id: 0,
                    pos_m: c(2 + step as i32, 3),
                    waiting: false,
                    plan: PlanDraw {
                        path_m: vec![c(start_x, 3), c(8, 3), c(8, 8)],
                        target_m: Some(c(8, 8)),
                        frontiers_m: vec![c(9, 9), c(3, 12)],
                        regions_m: vec![c(5, 10)],
                    },
                },
                RobotDraw {
                    id: 1,
                    pos_m: c(15, 10),
                    waiting: step > 2,
                    plan: PlanDraw {
                        regions_m: if step < 4 { vec![c(17, 2)] } else { vec![c(17, 2), c(1, 1)] },
                        ..PlanDraw::default()
                    },
                },
            ],
            corridors: vec![CorridorDraw {
                a: 0,
                b: 1,
                points_m: vec![c(9, 5), c(10, 5), c(11, 5)],
            }],
            links: if step % 2 == 0 { vec![(0, 1)] } else { vec![] },
        };
        if step == 5 {
            frame.corridors.clear();
            for r in &mut frame.robots {
                r.plan = PlanDraw::default();
            }
        }
        log.scene(step, &frame).unwrap();
        log.metrics(
            step,
            &MetricsFrame {
                global_coverage: 0.1 * step as f64,
                shared_coverage: 0.05 * step as f64,
                robot_coverage: &[0.1 * step as f64, 0.02],
                links: frame.links.len(),
            },
        )
        .unwrap();
        if step == 2 {
            log.event(step, EventLevel::Info, "link up 0-1").unwrap();
            log.event(step, EventLevel::Warning, "window missed 0-1 (missed=1)").unwrap();
        }
    }
    log.finish().unwrap().into_inner()
}

#[test]
fn small_log_reads_back_with_every_crc_checked() {
    let bytes = small_log();
    assert!(check_all_crcs(&bytes).unwrap() > 10);
    let messages = read_messages(&bytes);

    let topics: BTreeSet<&str> = messages.iter().map(|m| m.topic.as_str()).collect();
    let want: BTreeSet<&str> = [
        "/map/truth",
        "/robot_0/belief",
        "/robot_1/belief",
        "/scene",
        "/robot_0/plan",
        "/robot_0/frontiers",
        "/robot_1/frontiers",
        "/corridors",
        "/tf",
        "/events",
        "/metrics",
    ]
    .into();
    assert_eq!(topics, want);
    for m in &messages {
        let schema = match m.topic.as_str() {
            "/map/truth" | "/robot_0/belief" | "/robot_1/belief" => "foxglove.Grid",
            "/scene" | "/robot_0/plan" | "/robot_0/frontiers" | "/robot_1/frontiers"
            | "/corridors" => "foxglove.SceneUpdate",
            "/tf" => "foxglove.FrameTransforms",
            "/events" => "foxglove.Log",
            "/metrics" => "mace.Metrics",
            other => panic!("unexpected topic {other}"),
        };
        assert_eq!(m.schema_name, schema, "{}", m.topic);
        assert_eq!(m.schema_encoding, "jsonschema");
        assert_eq!(m.message_encoding, "json");
        assert_eq!(m.log_time, m.publish_time);
        // Step s is at s × 0.5 s, and the message's own timestamp says the same.
        assert_eq!(m.log_time % 500_000_000, 0);
        let stamp = match m.topic.as_str() {
            "/tf" => &m.json["transforms"][0]["timestamp"],
            // A scene update that clears its topic has no entities, but always its deletion.
            _ if m.schema_name == "foxglove.SceneUpdate" => &m.json["deletions"][0]["timestamp"],
            _ => &m.json["timestamp"],
        };
        let stamp_ns =
            stamp["sec"].as_u64().unwrap() * 1_000_000_000 + stamp["nsec"].as_u64().unwrap();
        assert_eq!(stamp_ns, m.log_time, "{}", m.topic);
    }
    let count = |topic: &str| messages.iter().filter(|m| m.topic == topic).count();
    assert_eq!(count("/map/truth"), 1);
    assert_eq!(count("/robot_0/belief"), 2);
    assert_eq!(count("/scene"), 6);
    let steps_of = |topic: &str| -> Vec<u64> {
        messages.iter().filter(|m| m.topic == topic).map(|m| m.log_time / 500_000_000).collect()
    };
    // Written only when they change; robot 1 never has a path or target, so it has no
    // plan topic at all.
    assert_eq!(steps_of("/robot_0/plan"), [0, 3, 5]);
    assert_eq!(steps_of("/robot_0/frontiers"), [0, 5]);
    assert_eq!(steps_of("/robot_1/frontiers"), [0, 4, 5]);
    assert_eq!(steps_of("/corridors"), [0, 5]);
    let entity_ids = |m: &Decoded| -> Vec<String> {
        let entities = m.json["entities"].as_array().unwrap();
        entities.iter().map(|e| e["id"].as_str().unwrap().to_owned()).collect()
    };
    for m in messages.iter().filter(|m| m.schema_name == "foxglove.SceneUpdate") {
        let deletions = m.json["deletions"].as_array().unwrap();
        assert_eq!(deletions.len(), 1, "{}: the topic is cleared first", m.topic);
        assert_eq!(deletions[0]["type"], 1, "{}: deletion of type ALL", m.topic);
        for e in m.json["entities"].as_array().unwrap() {
            assert_eq!(e["timestamp"], deletions[0]["timestamp"], "{}", m.topic);
        }
    }
    // Every plan message is the robot's whole plan, so the latest one alone is the state.
    let at = |topic: &str, step: u64| {
        messages.iter().find(|m| m.topic == topic && m.log_time == step * 500_000_000).unwrap()
    };
    assert_eq!(entity_ids(at("/robot_0/plan", 3)), ["robot_0/path", "robot_0/target"]);
    assert_eq!(entity_ids(at("/robot_0/frontiers", 0)), ["robot_0/frontiers", "robot_0/regions"]);
    assert_eq!(entity_ids(at("/robot_1/frontiers", 4)), ["robot_1/regions"]);
    let regions = &at("/robot_1/frontiers", 4).json["entities"][0]["cubes"];
    assert_eq!(regions.as_array().unwrap().len(), 2);
    assert_eq!(entity_ids(at("/corridors", 0)), ["corridor_0_1"]);
    for topic in ["/robot_0/plan", "/robot_0/frontiers", "/robot_1/frontiers", "/corridors"] {
        assert!(entity_ids(at(topic, 5)).is_empty(), "{topic} cleared at step 5");
    }
    assert_eq!(entity_ids(at("/scene", 0)), ["robot_0", "robot_1", "links"]);
    assert_eq!(entity_ids(at("/scene", 1)), ["robot_0", "robot_1"]);
    assert_eq!(count("/tf"), 6);
    assert_eq!(count("/events"), 2);
    let events: Vec<(u64, &str)> = messages
        .iter()
        .filter(|m| m.topic == "/events")
        .map(|m| (m.json["level"].as_u64().unwrap(), m.json["message"].as_str().unwrap()))
        .collect();
    assert_eq!(events, [(2, "link up 0-1"), (3, "window missed 0-1 (missed=1)")]);
    let last_metrics = messages.iter().rfind(|m| m.topic == "/metrics").unwrap();
    assert_eq!(last_metrics.json["step"], 5);
    assert_eq!(last_metrics.log_time, 2_500_000_000);

    // The summary makes the file seekable: statistics, chunk indexes, every channel.
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    assert_eq!(summary.stats.as_ref().unwrap().message_count, messages.len() as u64);
    assert!(!summary.chunk_indexes.is_empty());
    assert!(summary.chunk_indexes.iter().all(|c| c.compression == "zstd"));
    assert_eq!(summary.channels.len(), 11);
    assert_eq!(summary.metadata_indexes.len(), 1);
}

/// Offset of the body of the first chunk record (opcode 0x06) in an MCAP file.
fn first_chunk_body(bytes: &[u8]) -> usize {
    let mut at = 8; // the magic
    loop {
        let opcode = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
        if opcode == 0x06 {
            return at + 9;
        }
        at += 9 + len;
    }
}

#[test]
fn a_corrupted_chunk_crc_is_caught() {
    // Changing only the stored CRC leaves the data decodable, so reading fails only because
    // the CRC is checked: this proves the checks above are really on.
    let mut bytes = small_log();
    // Chunk body: start time, end time, uncompressed size (u64 each), then the CRC.
    let crc_at = first_chunk_body(&bytes) + 24;
    bytes[crc_at] ^= 0xff;
    let unchecked = mcap::MessageStream::new(&bytes).unwrap().collect::<Result<Vec<_>, _>>();
    assert!(unchecked.is_ok(), "without CRC checks the file still decodes");
    let checked =
        mcap::MessageStream::new_with_options(&bytes, ReadOptions::ValidateChunkCrcs.into())
            .unwrap()
            .collect::<Result<Vec<_>, _>>();
    assert!(matches!(checked, Err(mcap::McapError::BadChunkCrc { .. })), "{:?}", checked.err());
}

#[test]
fn every_message_matches_its_embedded_schema() {
    let messages = read_messages(&small_log());
    for m in &messages {
        let schema: Value = serde_json::from_str(&m.schema_text).unwrap();
        let validator = jsonschema::validator_for(&closed(&schema)).expect("a valid JSON Schema");
        if let Err(e) = validator.validate(&m.json) {
            panic!(
                "{} against its embedded {}: {e} at {}",
                m.topic, m.schema_name, e.instance_path
            );
        }
    }
}

#[test]
fn every_message_matches_the_official_foxglove_schema() {
    let Some(dir) = official_schemas() else { return };
    let messages = read_messages(&small_log());
    let mut checked = BTreeSet::new();
    for m in &messages {
        if m.schema_name == "mace.Metrics" {
            continue; // mace's own type, checked against its embedded schema above.
        }
        let official = load_official(&dir, &m.schema_name);
        // Closed, so a field Foxglove does not know (a typo) fails too.
        for schema in [official.clone(), closed(&official)] {
            let validator = jsonschema::validator_for(&schema).expect("official schema compiles");
            if let Err(e) = validator.validate(&m.json) {
                panic!(
                    "{} against official {}: {e} at {}",
                    m.topic, m.schema_name, e.instance_path
                );
            }
        }
        checked.insert(m.schema_name.clone());
    }
    assert_eq!(checked.len(), 4, "{checked:?}");
}

#[test]
fn the_official_schemas_reject_broken_messages() {
    let Some(dir) = official_schemas() else { return };
    let messages = read_messages(&small_log());
    let first = |topic: &str| messages.iter().find(|m| m.topic == topic).unwrap().json.clone();
    let grid = jsonschema::validator_for(&load_official(&dir, "foxglove.Grid")).unwrap();
    let scene = jsonschema::validator_for(&load_official(&dir, "foxglove.SceneUpdate")).unwrap();
    let log = jsonschema::validator_for(&load_official(&dir, "foxglove.Log")).unwrap();
    let closed_grid =
        jsonschema::validator_for(&closed(&load_official(&dir, "foxglove.Grid"))).unwrap();

    let good_grid = first("/map/truth");
    assert!(grid.is_valid(&good_grid));
    let mut missing = good_grid.clone();
    missing.as_object_mut().unwrap().remove("data");
    assert!(!grid.is_valid(&missing), "a grid without data");
    let mut wrong_type = good_grid.clone();
    wrong_type["column_count"] = json!("20");
    assert!(!grid.is_valid(&wrong_type), "a column count given as a string");
    let mut bad_enum = good_grid.clone();
    bad_enum["fields"][0]["type"] = json!(42);
    assert!(!grid.is_valid(&bad_enum), "an unknown numeric type");
    let mut typo = good_grid.clone();
    typo["cell_sizes"] = json!({ "x": 1.0, "y": 1.0 });
    assert!(!closed_grid.is_valid(&typo), "a misspelt field under the closed schema");

    let mut bad_scene = first("/scene");
    bad_scene["entities"][0]["spheres"][0]["color"]["a"] = json!("opaque");
    assert!(!scene.is_valid(&bad_scene), "a colour channel given as a string");

    let mut bad_log = first("/events");
    bad_log["level"] = json!(9);
    assert!(!log.is_valid(&bad_log), "a log level outside the enum");
}

#[test]
fn embedded_schemas_describe_the_official_fields() {
    let Some(dir) = official_schemas() else { return };
    for name in [schemas::GRID, schemas::SCENE_UPDATE, schemas::FRAME_TRANSFORMS, schemas::LOG] {
        let ours: Value = serde_json::from_str(&schemas::schema_text(name).unwrap()).unwrap();
        let official = load_official(&dir, name);
        assert_eq!(shape(&ours), shape(&official), "{name} differs from Foxglove's");
    }
}

#[test]
fn a_log_file_is_written_and_errors_name_it() {
    let dir = std::env::temp_dir().join(format!("mace-mcap-log-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("opportunistic-seed1.mcap");
    let mut log = TrialLog::create(&path, 1, &TrialLogOptions::default()).unwrap();
    log.truth(0, &small_truth()).unwrap();
    let err = log.belief(3, 4, &BeliefGrid::unknown(*small_truth().geometry())).unwrap_err();
    let text = format!("{err:#}");
    assert!(text.contains("opportunistic-seed1.mcap") && text.contains("robot 4"), "{text}");
    let err = log
        .metrics(
            1,
            &MetricsFrame {
                global_coverage: 1.5,
                shared_coverage: 0.0,
                robot_coverage: &[],
                links: 0,
            },
        )
        .unwrap_err();
    assert!(format!("{err:#}").contains("/metrics at step 1"), "{err:#}");
    log.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(read_messages(&bytes).len(), 1);
    let missing = dir.join("no-such-folder").join("x.mcap");
    let err = TrialLog::create(&missing, 1, &TrialLogOptions::default()).unwrap_err();
    assert!(format!("{err:#}").contains("no-such-folder"), "{err:#}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 14: a log that writes no grids (`--log summary`) declares no grid channels and no
/// grid schema; the first truth or belief message adds its own.
#[test]
fn grid_topics_are_declared_with_their_first_message() {
    let options = TrialLogOptions::default();
    let mut log = TrialLog::new(Cursor::new(Vec::new()), "s.mcap".into(), 3, &options).unwrap();
    let metrics = MetricsFrame {
        global_coverage: 0.5,
        shared_coverage: 0.25,
        robot_coverage: &[0.5, 0.5, 0.5],
        links: 0,
    };
    log.metrics(0, &metrics).unwrap();
    let bytes = log.finish().unwrap().into_inner();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    let topics: Vec<&str> = summary.channels.values().map(|c| c.topic.as_str()).collect();
    assert!(topics.iter().all(|t| !t.contains("belief") && *t != "/map/truth"), "{topics:?}");
    assert!(summary.schemas.values().all(|s| s.name != "foxglove.Grid"), "{:?}", summary.schemas);

    let mut log = TrialLog::new(Cursor::new(Vec::new()), "f.mcap".into(), 3, &options).unwrap();
    let truth = small_truth();
    log.truth(0, &truth).unwrap();
    log.belief(0, 2, &BeliefGrid::unknown(*truth.geometry())).unwrap();
    log.belief(1, 2, &BeliefGrid::unknown(*truth.geometry())).unwrap();
    let bytes = log.finish().unwrap().into_inner();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    let mut topics: Vec<&str> = summary.channels.values().map(|c| c.topic.as_str()).collect();
    topics.sort_unstable();
    assert!(topics.contains(&"/map/truth") && topics.contains(&"/robot_2/belief"), "{topics:?}");
    assert!(!topics.contains(&"/robot_0/belief"), "robot 0 wrote no belief: {topics:?}");
    let grids = summary.schemas.values().filter(|s| s.name == "foxglove.Grid").count();
    assert_eq!(grids, 1, "one grid schema shared by the grid topics");
    assert_eq!(read_messages(&bytes).len(), 3);
}

#[test]
fn bad_options_are_rejected() {
    for options in [
        TrialLogOptions { step_duration_s: 0.0, ..Default::default() },
        TrialLogOptions { step_duration_s: f64::NAN, ..Default::default() },
        TrialLogOptions { cell_size_m: -1.0, ..Default::default() },
    ] {
        let err = TrialLog::new(Cursor::new(Vec::new()), "x.mcap".into(), 1, &options).unwrap_err();
        assert!(err.to_string().starts_with("x.mcap: "), "{err}");
    }
}

/// What a synthetic trial wrote.
struct SyntheticReport {
    bytes: u64,
    messages: u64,
    beliefs: u64,
    write_s: f64,
}

/// A synthetic trial with the shape of a real one: a grid of 10 x 10 rooms (with one wall
/// cell in `clutter` turned at random, to defeat compression as a real map's irregular
/// walls do), `robots` random walkers revealing a disk around them, exchanges when close,
/// beliefs written every 10 steps and after each exchange that changed a map, the scene,
/// transforms and metrics every step. `write_s` counts only the time spent in the log.
fn synthetic_trial(
    side: u32,
    robots: usize,
    steps: u64,
    clutter: f64,
    options: &TrialLogOptions,
    path: &Path,
) -> SyntheticReport {
    const SENSE_CELLS: i32 = 12;
    const COMM_CELLS: i32 = 40;
    let geom = GridGeometry::new(side, side, 1.0, [0.0, 0.0]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // Rooms of 10 x 10 cells with a door in the middle of each wall.
    let truth_cells: Vec<Truth> = (0..geom.len())
        .map(|i| {
            let c = geom.cell(i);
            let wall = (c.x % 10 == 0 && c.y % 10 != 5) || (c.y % 10 == 0 && c.x % 10 != 5);
            if wall != rng.random_bool(clutter) { Truth::Occupied } else { Truth::Free }
        })
        .collect();
    let truth = TruthGrid::from_cells(geom, truth_cells).unwrap();
    let mut beliefs: Vec<BeliefGrid> = (0..robots).map(|_| BeliefGrid::unknown(geom)).collect();
    let mut pos: Vec<Cell> = (0..robots).map(|k| Cell::new(5 + k as i32, 5)).collect();
    let mut goal: Vec<Cell> = pos.clone();

    let mut write_s = 0.0;
    // Evaluates the expression, adding the time it took to `write_s`.
    macro_rules! timed {
        ($e:expr) => {{
            let started = Instant::now();
            let value = $e;
            write_s += started.elapsed().as_secs_f64();
            value
        }};
    }
    let mut log = timed!(TrialLog::create(path, robots, options).unwrap());
    timed!(log.truth(0, &truth).unwrap());
    let mut beliefs_written = 0;
    let mut messages = 1;
    let centre = |c: Cell| geom.cell_center_m(c);
    let mut plans = vec![PlanDraw::default(); robots];
    for step in 0..steps {
        // Corridors move every 100 steps (one scene update), and a robot replans when it
        // reaches its goal (two: its plan and its frontiers).
        let mut replans = u64::from(robots >= 2 && step % 100 == 0);
        for k in 0..robots {
            // Walk one cell towards the goal (walls are ignored: this is about file size).
            if pos[k] == goal[k] {
                goal[k] = Cell::new(
                    rng.random_range(1..side as i32 - 1),
                    rng.random_range(1..side as i32 - 1),
                );
                plans[k] = synthetic_plan(pos[k], goal[k], k, side, &mut rng, &centre);
                replans += 2;
            }
            pos[k].x += (goal[k].x - pos[k].x).signum();
            pos[k].y += (goal[k].y - pos[k].y).signum();
            for dy in -SENSE_CELLS..=SENSE_CELLS {
                for dx in -SENSE_CELLS..=SENSE_CELLS {
                    let c = Cell::new(pos[k].x + dx, pos[k].y + dy);
                    if dx * dx + dy * dy <= SENSE_CELLS * SENSE_CELLS
                        && let Some(t) = truth.get(c)
                    {
                        beliefs[k].set(geom.idx(c), Belief::from(t));
                    }
                }
            }
        }
        let mut links = Vec::new();
        let mut exchanged = vec![false; robots];
        for a in 0..robots {
            for b in a + 1..robots {
                if pos[a].dist2_cells(pos[b]) <= i64::from(COMM_CELLS * COMM_CELLS) {
                    links.push((a, b));
                    let mut changed = false;
                    for i in 0..geom.len() {
                        let fused = beliefs[a].at(i).fuse(beliefs[b].at(i));
                        changed |= fused != beliefs[a].at(i) || fused != beliefs[b].at(i);
                        beliefs[a].set(i, fused);
                        beliefs[b].set(i, fused);
                    }
                    exchanged[a] |= changed;
                    exchanged[b] |= changed;
                    if changed {
                        let text = format!("exchange {a}-{b}");
                        timed!(log.event(step, EventLevel::Info, &text).unwrap());
                        messages += 1;
                    }
                }
            }
        }
        for k in 0..robots {
            if step % 10 == 0 || exchanged[k] {
                timed!(log.belief(step, k, &beliefs[k]).unwrap());
                beliefs_written += 1;
                messages += 1;
            }
        }
        let frame = SceneFrame {
            robots: (0..robots)
                .map(|k| RobotDraw {
                    id: k,
                    pos_m: centre(pos[k]),
                    waiting: step % 50 < 5,
                    plan: plans[k].clone(),
                })
                .collect(),
            corridors: if robots >= 2 {
                let y = 100 + (step / 100) as i32;
                vec![CorridorDraw {
                    a: 0,
                    b: 1,
                    points_m: (0..30).map(|x| centre(Cell::new(100 + x, y))).collect(),
                }]
            } else {
                vec![]
            },
            links,
        };
        timed!(log.scene(step, &frame).unwrap());
        let known =
            |b: &BeliefGrid| b.cells().iter().filter(|c| **c == Belief::Free).count() as f64;
        let free = truth.free_count() as f64;
        let robot_coverage: Vec<f64> = beliefs.iter().map(|b| known(b) / free).collect();
        let metrics = MetricsFrame {
            global_coverage: robot_coverage.iter().copied().fold(0.0, f64::max),
            shared_coverage: robot_coverage.iter().copied().fold(1.0, f64::min),
            robot_coverage: &robot_coverage,
            links: frame.links.len(),
        };
        timed!(log.metrics(step, &metrics).unwrap());
        messages += 3 + replans;
    }
    timed!(log.finish().unwrap());
    let bytes = std::fs::metadata(path).unwrap().len();
    SyntheticReport { bytes, messages, beliefs: beliefs_written, write_s }
}

/// A plan as a real robot makes one at `pos`: a straight path to `goal`, 25 frontiers
/// around it and 6 region points.
fn synthetic_plan(
    pos: Cell,
    goal: Cell,
    k: usize,
    side: u32,
    rng: &mut ChaCha8Rng,
    centre: &impl Fn(Cell) -> [f64; 2],
) -> PlanDraw {
    let steps_to_goal = (goal.x - pos.x).abs().max((goal.y - pos.y).abs());
    let lerp = |a: i32, b: i32, t: f64| a + (f64::from(b - a) * t).round() as i32;
    let near =
        |rng: &mut ChaCha8Rng, a: i32| (a + rng.random_range(-30..=30)).clamp(0, side as i32 - 1);
    PlanDraw {
        path_m: (0..=steps_to_goal)
            .map(|s| {
                let t = f64::from(s) / f64::from(steps_to_goal.max(1));
                centre(Cell::new(lerp(pos.x, goal.x, t), lerp(pos.y, goal.y, t)))
            })
            .collect(),
        target_m: Some(centre(goal)),
        frontiers_m: (0..25)
            .map(|_| centre(Cell::new(near(rng, pos.x), near(rng, pos.y))))
            .collect(),
        regions_m: (0..6).map(|r| centre(Cell::new(20 + 30 * r, 20 + 20 * k as i32))).collect(),
    }
}

#[test]
fn a_small_synthetic_trial_reads_back() {
    let path =
        std::env::temp_dir().join(format!("mace-synthetic-small-{}.mcap", std::process::id()));
    let report = synthetic_trial(60, 3, 40, 0.05, &TrialLogOptions::default(), &path);
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    check_all_crcs(&bytes).unwrap();
    assert_eq!(read_messages(&bytes).len() as u64, report.messages);
    assert!(report.beliefs >= 12, "{} beliefs", report.beliefs);
}

#[test]
#[ignore = "release-build measurement; see the module docs"]
fn maze_sized_trial_stays_under_20_mb() {
    // Clutter 0.15 turns one cell in seven: far noisier than any real map, so this bounds
    // what irregular walls cost.
    for clutter in [0.0, 0.15] {
        let path =
            std::env::temp_dir().join(format!("mace-synthetic-maze-{}.mcap", std::process::id()));
        let report = synthetic_trial(250, 3, 1000, clutter, &TrialLogOptions::default(), &path);
        let bytes = std::fs::read(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        println!(
            "250x250, 3 robots, 1000 steps, clutter {clutter}: {:.2} MB, {} messages \
             ({} beliefs), {:.2} s in the log",
            report.bytes as f64 / 1e6,
            report.messages,
            report.beliefs,
            report.write_s
        );
        check_all_crcs(&bytes).unwrap();
        assert!(report.bytes < 20_000_000, "{} bytes", report.bytes);
    }
}

#[test]
fn the_shipped_layout_shows_topics_the_log_writes() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/foxglove-layout.json");
    let layout: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let written: BTreeSet<String> = read_messages(&small_log())
        .into_iter()
        .map(|m| m.topic)
        .chain((0..3).map(belief_topic))
        .chain((0..3).map(plan_topic))
        .chain((0..3).map(frontiers_topic))
        .collect();
    let panels = layout["configById"].as_object().expect("configById");

    // Every panel the mosaic places exists, and every panel is placed.
    fn leaves<'a>(node: &'a Value, out: &mut Vec<&'a str>) {
        match node {
            Value::String(id) => out.push(id),
            _ => {
                leaves(&node["first"], out);
                leaves(&node["second"], out);
            }
        }
    }
    let mut placed = Vec::new();
    leaves(&layout["layout"], &mut placed);
    let placed: BTreeSet<&str> = placed.into_iter().collect();
    assert_eq!(placed, panels.keys().map(String::as_str).collect());
    let kinds: BTreeSet<&str> = placed.iter().map(|id| id.split('!').next().unwrap()).collect();
    assert_eq!(kinds, ["3D", "Plot", "RosOut"].into());

    let three_d = &layout["configById"]["3D!mace-map"];
    assert_eq!(three_d["followTf"], messages::MAP_FRAME);
    for topic in three_d["topics"].as_object().unwrap().keys() {
        assert!(written.contains(topic), "3D panel shows {topic}, which no log has");
    }
    // The scene topics a log may write are all shown (plans for the default team of 3).
    let scene_topics = [TOPIC_SCENE.to_owned(), TOPIC_CORRIDORS.to_owned()];
    let per_robot = (0..3).flat_map(|k| [plan_topic(k), frontiers_topic(k)]);
    for topic in scene_topics.into_iter().chain(per_robot) {
        assert_eq!(three_d["topics"][&topic]["visible"], true, "3D panel hides {topic}");
    }
    for grid in ["/map/truth", "/robot_0/belief"] {
        assert_eq!(three_d["topics"][grid]["colorField"], "value", "{grid}");
    }
    let log = &layout["configById"]["RosOut!mace-events"];
    assert_eq!(log["topicToRender"], TOPIC_EVENTS);
    let metrics_fields: Vec<String> = read_messages(&small_log())
        .into_iter()
        .find(|m| m.topic == TOPIC_METRICS)
        .map(|m| m.json.as_object().unwrap().keys().cloned().collect())
        .unwrap();
    for path in layout["configById"]["Plot!mace-coverage"]["paths"].as_array().unwrap() {
        let value = path["value"].as_str().unwrap();
        let field = value.strip_prefix("/metrics.").expect("a /metrics path");
        assert!(metrics_fields.iter().any(|f| f == field), "plot of {value}");
    }
}
