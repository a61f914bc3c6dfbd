//! End-to-end tests of the `mace` binary: exit statuses, one-line error reports naming the
//! file and the problem, and the outputs of `maps`, `map show` and `scen`.
//!
//! Malformed inputs are written to a fresh folder under the system temp dir. Tests that use
//! the public benchmark files in `../shared/maps/` skip (with a printed reason) when that
//! folder is absent, unless `MACE_REQUIRE_SHARED=1`.

mod common;
use common::{SMALL_CONFIG, TempDir, mace, room_map, text};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Asserts `out` failed as bad input with exactly one stderr line containing every `want`.
fn assert_bad_input(out: &Output, wants: &[&str]) {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "want one line, got {stderr:?}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    for want in wants {
        assert!(lines[0].contains(want), "{stderr:?} lacks {want:?}");
    }
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("temp paths are UTF-8")
}

/// `<repo root>/../shared/maps`, or `None` after printing why.
fn shared_maps() -> Option<PathBuf> {
    let maps = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/maps");
    if maps.is_dir() {
        return Some(maps);
    }
    if std::env::var("MACE_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("MACE_REQUIRE_SHARED=1 but {} is not a directory", maps.display());
    }
    println!("skipped: {} is absent (set MACE_REQUIRE_SHARED=1 to fail instead)", maps.display());
    None
}

const ROS_YAML: &str = "image: IMAGE\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n\
                        occupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn malformed_maps_are_one_line_bad_input() {
    let dir = TempDir::new("malformed");
    let cases: [(&str, String, &[&str]); 7] = [
        ("truncated.map", "type octile\nheight 3\n".into(), &["line 3", "width"]),
        (
            "short_row.map",
            "type octile\nheight 2\nwidth 3\nmap\n...\n..\n".into(),
            &["line 6: row has 2 cells, expected 3"],
        ),
        (
            "bad_char.map",
            "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n".into(),
            &["line 6, column 2: unknown map character 'x'"],
        ),
        ("fixture.txt", "#..\n#.\n".into(), &["line 2: row has 2 cells, expected 3"]),
        (
            "no_image.yaml",
            ROS_YAML.replace("IMAGE", "missing.pgm"),
            &["image `missing.pgm`: cannot read", "missing.pgm"],
        ),
        ("bad.yaml", "image: a.pgm\norigin: [1, 2\n".into(), &["line 3", "bad YAML"]),
        (
            "no_resolution.yaml",
            ROS_YAML.replace("resolution: 0.05\n", ""),
            &["field `resolution`: missing"],
        ),
    ];
    for (name, contents, wants) in cases {
        let path = dir.file(name, contents);
        let png = dir.0.join(format!("{name}.png"));
        let out = mace(&["map", "show", "--map", path_str(&path), "--png", path_str(&png)]);
        let mut all = vec![path_str(&path)];
        all.extend_from_slice(wants);
        assert_bad_input(&out, &all);
        assert!(!png.exists(), "{name}: no PNG on failure");
    }
}

#[test]
fn undecodable_ros_image_is_bad_input() {
    let dir = TempDir::new("badimage");
    dir.file("m.pgm", "this is no image");
    let yaml = dir.file("m.yaml", ROS_YAML.replace("IMAGE", "m.pgm"));
    let out = mace(&["map", "show", "--map", path_str(&yaml), "--png", "unused.png"]);
    assert_bad_input(&out, &[path_str(&yaml), "image `m.pgm`", "not a PGM or PNG"]);
}

#[test]
fn unknown_name_and_missing_file_are_bad_input() {
    let out = mace(&["map", "show", "--map", "atlantis", "--png", "unused.png"]);
    assert_bad_input(&out, &["unknown map `atlantis`", "shipped:"]);
    let out = mace(&["map", "show", "--map", "no/such/dir.map", "--png", "unused.png"]);
    assert_bad_input(&out, &["no/such/dir.map: cannot read"]);
}

#[test]
fn usage_errors_exit_2() {
    let out = mace(&["map", "show", "--png", "x.png"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let out = mace(&["map", "show", "--map", "m.map", "--png", "x.png", "--scale", "0"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
}

#[test]
fn map_show_writes_a_scaled_png() {
    let dir = TempDir::new("show");
    let map = dir.file("m.map", "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n");
    let png = dir.0.join("m.png");
    let out =
        mace(&["map", "show", "--map", path_str(&map), "--png", path_str(&png), "--scale", "4"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("12 x 8 px"), "{}", text(&out.stdout));
    let img = image::open(&png).expect("a readable PNG").into_rgb8();
    assert_eq!(img.dimensions(), (12, 8));
    assert_eq!(img.get_pixel(5, 2).0, [0, 0, 0], "cell (1, 0) is a wall");
    assert_eq!(img.get_pixel(0, 0).0, [255, 255, 255]);
    assert_eq!(img.get_pixel(5, 6).0, [255, 255, 255]);
}

#[test]
fn map_show_reads_a_ros_map_beside_its_yaml() {
    let dir = TempDir::new("ros");
    // Three columns: free, occupied, unknown (a wall in a ground truth).
    dir.file("room.pgm", "P2\n3 1\n255\n254 0 205\n");
    let yaml = dir.file("room.yaml", ROS_YAML.replace("IMAGE", "room.pgm"));
    let png = dir.0.join("room.png");
    let out = mace(&["map", "show", "--map", path_str(&yaml), "--png", path_str(&png)]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("0.05 m per cell"), "{}", text(&out.stdout));
    let img = image::open(&png).expect("a readable PNG").into_rgb8();
    let row: Vec<[u8; 3]> = (0..3).map(|x| img.get_pixel(x, 0).0).collect();
    assert_eq!(row, [[255; 3], [0; 3], [0; 3]]);
}

#[test]
fn map_generate_reproduces_a_shipped_map_and_scales() {
    let dir = TempDir::new("generate");
    let same = dir.0.join("maze.map");
    let out = mace(&["map", "generate", "--generator", "maze", "--out", path_str(&same)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let shipped = fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/maze.map")).unwrap();
    assert!(fs::read(&same).unwrap() == shipped, "default parameters give the shipped maze");
    let big = dir.0.join("big.map");
    let out = mace(&[
        "map",
        "generate",
        "--generator",
        "urban",
        "--width-m",
        "120",
        "--height-m",
        "90",
        "--out",
        path_str(&big),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(fs::read_to_string(&big).unwrap().starts_with("type octile\nheight 90\nwidth 120\n"));
    assert_bad_input(
        &mace(&["map", "generate", "--generator", "moon", "--out", path_str(&big)]),
        &["unknown generator `moon`"],
    );
    assert_bad_input(
        &mace(&[
            "map",
            "generate",
            "--generator",
            "maze",
            "--width-m",
            "3",
            "--out",
            path_str(&big),
        ]),
        &["generator `maze`", "width_m"],
    );
}

#[test]
fn maps_lists_a_header() {
    let out = mace(&["maps"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.starts_with("name "), "{stdout}");
    assert!(stdout.lines().count() >= 2, "{stdout}");
}

#[test]
fn scen_reports_mismatches_with_status_1() {
    let dir = TempDir::new("scen");
    let map = dir.file("m.map", "type octile\nheight 2\nwidth 3\nmap\n...\n...\n");
    let scen = dir.file(
        "m.scen",
        "version 1\n0\tm.map\t3\t2\t0\t0\t2\t0\t2\n0\tm.map\t3\t2\t0\t0\t2\t1\t3\n",
    );
    let out = mace(&["scen", "--map", path_str(&map), "--scen", path_str(&scen)]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    assert!(
        stdout
            .contains("line 3: start (0, 0) goal (2, 1): expected 3.00000000, computed 2.41421356"),
        "{stdout}"
    );
    assert!(stdout.contains("1 of 2 scenarios match"), "{stdout}");

    let bad = dir.file("bad.scen", "version 1\n0 m.map 3 2 0 0\n");
    let out = mace(&["scen", "--map", path_str(&map), "--scen", path_str(&bad)]);
    assert_bad_input(&out, &[path_str(&bad), "line 2: 6 fields, expected 9"]);
    let other = dir.file("other.scen", "version 1\n0 m.map 4 2 0 0 1 0 1\n");
    let out = mace(&["scen", "--map", path_str(&map), "--scen", path_str(&other)]);
    assert_bad_input(&out, &[path_str(&other), "line 2: scenario is for a 4 x 2 map"]);
}

#[test]
fn scen_on_shared_benchmark_matches() {
    let Some(maps) = shared_maps() else { return };
    let dir = maps.join("movingai");
    let map = dir.join("maze-32-32-2.map");
    let scen = dir.join("maze-32-32-2-random-1.scen");
    let out = mace(&["scen", "--map", path_str(&map), "--scen", path_str(&scen)]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("333 of 333 scenarios match"), "{stdout}");
    assert_eq!(stdout.lines().count(), 1, "no mismatch lines: {stdout}");
}

// ---------------------------------------------------------------------------------------
// `mace run` and `mace merge`: every output file, kill and resume, shards and merge, thread
// counts, bad input. A 40 x 30 room map and a small config keep each run near a second in
// a debug build.
// ---------------------------------------------------------------------------------------

/// A temp dir holding `room.txt` and `small.yaml`.
fn run_fixture(tag: &str) -> (TempDir, PathBuf, PathBuf) {
    let dir = TempDir::new(tag);
    let map = dir.file("room.txt", room_map());
    let cfg = dir.file("small.yaml", SMALL_CONFIG);
    (dir, map, cfg)
}

/// `mace run --map MAP --config CFG --out OUT` plus `extra`, asserting success.
fn mace_run(map: &Path, cfg: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args =
        vec!["run", "--map", path_str(map), "--config", path_str(cfg), "--out", path_str(out)];
    args.extend_from_slice(extra);
    let output = mace(&args);
    assert_eq!(output.status.code(), Some(0), "mace {args:?}: {}", text(&output.stderr));
    output
}

const SUMMARY_COLUMNS: [&str; 27] = [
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

const WINDOWS_COLUMNS: [&str; 20] = [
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

/// A CSV file as its header and rows of fields.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader =
        csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = reader.headers().expect("a header").iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.expect("a CSV row").iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// The reproducible content of a run directory: summary.csv without the wall-clock columns,
/// and progress.csv, windows.csv, aggregate.csv and comparisons.csv whole.
fn reproducible_csvs(dir: &Path) -> (Vec<Vec<String>>, String, String, String, String) {
    let (header, rows) = read_csv(&dir.join("summary.csv"));
    let wall: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| *h == "planner_s" || *h == "wall_s")
        .map(|(i, _)| i)
        .collect();
    assert_eq!(wall.len(), 2, "{header:?}");
    let mut kept = vec![header];
    kept.extend(rows);
    let kept = kept
        .into_iter()
        .map(|r| {
            r.into_iter().enumerate().filter(|(i, _)| !wall.contains(i)).map(|(_, f)| f).collect()
        })
        .collect();
    let read =
        |name: &str| fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    (
        kept,
        read("progress.csv"),
        read("windows.csv"),
        read("aggregate.csv"),
        read("comparisons.csv"),
    )
}

/// Checks that every trial's window and meeting counters in `dir/summary.csv` are the counts
/// README defines over its rows in `dir/windows.csv`, that those rows come in canonical order
/// and that their per-robot lists have one value per robot. Returns the number of rows per
/// outcome.
fn reconcile_windows(dir: &Path) -> std::collections::BTreeMap<String, usize> {
    let (header, summary) = read_csv(&dir.join("summary.csv"));
    let (wheader, windows) = read_csv(&dir.join("windows.csv"));
    assert_eq!(wheader, WINDOWS_COLUMNS);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let wcol = |name: &str| WINDOWS_COLUMNS.iter().position(|h| *h == name).unwrap();
    let mut outcomes = std::collections::BTreeMap::new();
    let mut next = 0;
    for r in &summary {
        let trial = &r[..3];
        let rows: Vec<&Vec<String>> = windows.iter().filter(|w| &w[..3] == trial).collect();
        // The trial's rows are contiguous, in summary order, sorted by close step then robots.
        assert!(windows[next..next + rows.len()].iter().all(|w| &w[..3] == trial), "{trial:?}");
        next += rows.len();
        let key = |w: &Vec<String>| {
            let robots: Vec<u64> = w[4].split(';').map(|x| x.parse().unwrap()).collect();
            (w[wcol("closed_step")].parse::<u64>().unwrap(), robots)
        };
        assert!(rows.windows(2).all(|p| key(p[0]) < key(p[1])), "{trial:?}: order");
        let count = |f: &dyn Fn(&Vec<String>) -> bool| rows.iter().filter(|w| f(w)).count() as u64;
        let outcome = |w: &Vec<String>| w[wcol("outcome")].clone();
        let window = |w: &Vec<String>| w[wcol("kind")] == "window";
        let due = |w: &Vec<String>| window(w) && outcome(w) != "open_at_end";
        let met = |w: &Vec<String>| window(w) && outcome(w).starts_with("met_");
        let per_robot = |w: &Vec<String>, c: &str| -> Vec<String> {
            let v: Vec<String> = w[wcol(c)].split(';').map(String::from).collect();
            assert_eq!(v.len(), w[4].split(';').count(), "{trial:?} {c}: one value per robot");
            v
        };
        let attended: u64 = rows
            .iter()
            .filter(|w| due(w))
            .map(|w| per_robot(w, "arrived_step").iter().filter(|a| !a.is_empty()).count() as u64)
            .sum();
        let sum = |c: &str| -> u64 {
            rows.iter().flat_map(|w| per_robot(w, c)).map(|v| v.parse::<u64>().unwrap()).sum()
        };
        let want = [
            ("windows_scheduled", count(&due)),
            ("windows_successful", count(&met)),
            ("windows_missed", count(&|w| window(w) && outcome(w) == "missed")),
            ("forced_rendezvous", count(&|w| due(w) && w[wcol("forced")] == "true")),
            ("windows_attended", attended),
            ("meetings", count(&|w| w[wcol("kind")] == "meeting" && outcome(w) == "met")),
            ("wait_steps", sum("waited_steps")),
            ("comm_travel_steps", sum("travel_steps")),
        ];
        for (name, value) in want {
            assert_eq!(r[col(name)], value.to_string(), "{trial:?}: {name}");
        }
        for w in rows {
            *outcomes.entry(format!("{} {}", w[1], outcome(w))).or_insert(0) += 1;
            let robots = w[4].split(';').count();
            assert_eq!(robots, if window(w) { 2 } else { r[col("team_size")].parse().unwrap() });
            for ((p, why), arrived) in per_robot(w, "pursued")
                .iter()
                .zip(per_robot(w, "why_not"))
                .zip(per_robot(w, "arrived_step"))
            {
                assert_eq!(p == "true", why.is_empty(), "{w:?}: a reason exactly when not pursued");
                assert!(p == "true" || arrived.is_empty(), "{w:?}: only a pursuer arrives");
            }
        }
    }
    assert_eq!(next, windows.len(), "every windows.csv row belongs to a trial of summary.csv");
    outcomes
}

/// `<repo root>/../shared/foxglove-schemas`, or `None` after printing why.
fn shared_schemas() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/foxglove-schemas");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("MACE_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("MACE_REQUIRE_SHARED=1 but {} is not a directory", dir.display());
    }
    println!("skipped official schema checks: {} is absent", dir.display());
    None
}

/// Reads an MCAP log with every CRC checked and validates each message against its embedded
/// schema and, for Foxglove types, against Foxglove's published schema when available.
/// Returns the number of messages per topic, the entity ids of every scene topic (`/scene`,
/// `/robot_<k>/plan`, `/robot_<k>/frontiers`, `/corridors`; e.g. `robot_0/path`,
/// `corridor_0_1`) and the `/events` lines.
fn check_mcap(path: &Path, schemas: Option<&Path>) -> LogContents {
    use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
    use std::io::Read as _;
    let bytes = fs::read(path).unwrap();
    let shown = path.display();
    // Every record, with chunk, data-section and summary CRCs checked.
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true),
    );
    let mut cursor = std::io::Cursor::new(&bytes);
    while let Some(event) = reader.next_event() {
        match event.unwrap_or_else(|e| panic!("{shown}: {e}")) {
            LinearReadEvent::ReadRequest(n) => {
                let read = cursor.read(reader.insert(n)).unwrap();
                reader.notify_read(read);
            }
            LinearReadEvent::Record { .. } => {}
        }
    }
    let mut validators: std::collections::BTreeMap<(String, bool), jsonschema::Validator> =
        Default::default();
    let mut contents = LogContents::default();
    let stream = mcap::MessageStream::new_with_options(
        &bytes,
        mcap::read::Options::ValidateChunkCrcs.into(),
    )
    .unwrap();
    for m in stream {
        let m = m.unwrap_or_else(|e| panic!("{shown}: {e}"));
        let schema = m.channel.schema.as_ref().expect("a schema");
        let json: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
        let mut check = |official: bool| {
            let key = (schema.name.clone(), official);
            let validator = validators.entry(key).or_insert_with(|| {
                let text = if official {
                    let file = schema.name.strip_prefix("foxglove.").expect("a Foxglove type");
                    fs::read_to_string(schemas.unwrap().join(format!("{file}.json"))).unwrap()
                } else {
                    String::from_utf8(schema.data.to_vec()).unwrap()
                };
                let value: serde_json::Value = serde_json::from_str(&text).unwrap();
                jsonschema::validator_for(&value).expect("a valid JSON Schema")
            });
            if let Err(e) = validator.validate(&json) {
                panic!(
                    "{shown}: {} against {} (official {official}): {e}",
                    m.channel.topic, schema.name
                );
            }
        };
        check(false);
        if schemas.is_some() && schema.name.starts_with("foxglove.") {
            check(true);
        }
        if schema.name == "foxglove.SceneUpdate" {
            for e in json["entities"].as_array().unwrap() {
                contents.scene_ids.insert(e["id"].as_str().unwrap().to_string());
            }
        }
        if m.channel.topic == "/events" {
            contents.events.push(json["message"].as_str().unwrap().to_string());
        }
        *contents.counts.entry(m.channel.topic.clone()).or_insert(0) += 1;
    }
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    contents.declared = summary.channels.values().map(|c| c.topic.clone()).collect();
    contents
}

/// What [`check_mcap`] found in a log.
#[derive(Default)]
struct LogContents {
    counts: std::collections::BTreeMap<String, usize>,
    scene_ids: std::collections::BTreeSet<String>,
    events: Vec<String>,
    /// Every channel the file declares, with or without messages.
    declared: std::collections::BTreeSet<String>,
}

#[test]
fn run_writes_every_output() {
    let (dir, map, cfg) = run_fixture("run-all");
    let out = dir.0.join("out");
    let output =
        mace_run(&map, &cfg, &out, &["--seeds", "2", "--threads", "2", "--strategy", "paper"]);
    let stdout = text(&output.stdout);
    assert!(stdout.contains("change in finish time; negative = faster"), "{stdout}");
    assert!(stdout.contains("95% interval") && stdout.contains("won/lost/tied"), "{stdout}");
    let stderr = text(&output.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 7, "the map's values, then one progress line per trial: {stderr}");
    assert!(lines[0].starts_with("room: 40 x 30 cells of 1 m; config defaults scaled"), "{stderr}");
    assert!(lines[0].contains("Δc 40 steps, δ 15 steps, graph spacing 3 m (3 cells)"), "{stderr}");

    let (header, rows) = read_csv(&out.join("summary.csv"));
    assert_eq!(header, SUMMARY_COLUMNS);
    let order: Vec<(String, String)> = rows.iter().map(|r| (r[2].clone(), r[1].clone())).collect();
    let want: Vec<(String, String)> = ["0", "1"]
        .iter()
        .flat_map(|s| {
            ["mace", "rendezvous", "opportunistic"].map(|st| (s.to_string(), st.to_string()))
        })
        .collect();
    assert_eq!(order, want, "canonical order: seed, then strategy");
    for r in &rows {
        assert_eq!(r[0], "room");
        assert_eq!(r[5], "true", "{r:?}");
        assert_eq!(r[9], "3");
        assert_eq!(r[10].split(';').count(), 3, "one distance per robot");
        let shared: f64 = r[7].parse().unwrap();
        assert!(shared >= 0.99, "{r:?}");
    }
    // The same seed starts every strategy in the same cell.
    assert_eq!((&rows[0][3], &rows[0][4]), (&rows[2][3], &rows[2][4]));

    let (header, progress) = read_csv(&out.join("progress.csv"));
    assert_eq!(header, ["map", "strategy", "seed", "step", "global_coverage", "shared_coverage"]);
    for r in &rows {
        let steps: Vec<u64> = progress
            .iter()
            .filter(|p| p[1] == r[1] && p[2] == r[2])
            .map(|p| p[3].parse().unwrap())
            .collect();
        let last: u64 = r[6].parse().unwrap();
        let want: Vec<u64> = (0..=last).filter(|s| s.is_multiple_of(10) || *s == last).collect();
        assert_eq!(steps, want, "{r:?}");
    }
    let step0 = progress.iter().find(|p| p[3] == "0").unwrap();
    assert!(step0[4].parse::<f64>().unwrap() > 0.0, "step 0 has the first sensing: {step0:?}");

    let outcomes = reconcile_windows(&out);
    for want in ["mace missed", "rendezvous met"] {
        assert!(outcomes.contains_key(want), "no `{want}` row: {outcomes:?}");
    }
    assert!(outcomes.keys().any(|k| k.starts_with("mace met_")), "{outcomes:?}");
    assert!(outcomes.keys().all(|k| !k.starts_with("opportunistic")), "{outcomes:?}");

    let (header, agg) = read_csv(&out.join("aggregate.csv"));
    assert_eq!(header[..5], ["map", "strategy", "trials", "finished", "mean_steps"]);
    assert_eq!(agg.len(), 3);
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    let opp = agg.iter().find(|a| a[1] == "opportunistic").unwrap();
    assert_eq!(opp[at("pairs_vs_opportunistic")], "", "no comparison with itself");
    let mace = agg.iter().find(|a| a[1] == "mace").unwrap();
    assert_eq!(mace[at("pairs_vs_opportunistic")], "2");
    let verdict = &mace[at("mean_verdict_vs_opportunistic")];
    assert!(["faster", "slower", "no clear difference"].contains(&verdict.as_str()), "{verdict}");
    assert!(agg.iter().all(|a| a[2] == "2"));
    let (header, comparisons) = read_csv(&out.join("comparisons.csv"));
    assert_eq!(header[..4], ["map", "strategy", "baseline", "pairs"]);
    assert_eq!(comparisons.len(), 6, "every ordered pair of the three strategies");

    for stem in ["finish_steps_room", "coverage_room"] {
        let img = image::open(out.join("plots").join(format!("{stem}.png"))).expect("a PNG");
        assert!(img.width() > 400 && img.height() > 300);
        let svg = fs::read_to_string(out.join("plots").join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{stem}.svg");
    }

    let manifest: serde_yaml::Value =
        serde_yaml::from_str(&fs::read_to_string(out.join("run.yaml")).unwrap()).unwrap();
    assert_eq!(manifest["seeds"], 2);
    assert_eq!(manifest["maps"][0]["name"], "room");
    assert_eq!(manifest["maps"][0]["config"]["team_size"], 3);
    assert_eq!(manifest["maps"][0]["config"]["windows"]["interval_steps"], 40);
    assert!(manifest["command"].as_str().unwrap().starts_with("mace run --map "));

    let schemas = shared_schemas();
    let mut logs: Vec<PathBuf> =
        fs::read_dir(out.join("trials")).unwrap().map(|e| e.unwrap().path()).collect();
    logs.sort();
    assert_eq!(logs.len(), 6, "{logs:?}");
    for (log, r) in
        logs.iter().zip(["mace", "opportunistic", "rendezvous"].into_iter().flat_map(|s| [s, s]))
    {
        assert_eq!(log.extension().unwrap(), "mcap", "no .part file left: {}", log.display());
        assert!(log.file_name().unwrap().to_str().unwrap().starts_with(r));
        let log_contents = check_mcap(log, schemas.as_deref());
        let counts = &log_contents.counts;
        for topic in [
            "/map/truth",
            "/robot_0/belief",
            "/robot_2/belief",
            "/scene",
            "/robot_0/plan",
            "/robot_2/plan",
            "/robot_1/frontiers",
            "/tf",
            "/events",
            "/metrics",
        ] {
            assert!(counts.get(topic).is_some_and(|&n| n > 0), "{}: no {topic}", log.display());
        }
        // Plans are written when they change, not every step.
        assert!(counts["/robot_0/plan"] < counts["/scene"], "{}: {counts:?}", log.display());
        assert_eq!(counts.contains_key("/corridors"), r == "mace", "{}", log.display());
        assert_eq!(counts["/map/truth"], 1);
        assert_eq!(counts["/scene"], counts["/metrics"]);
        let ids = &log_contents.scene_ids;
        for id in ["robot_0", "robot_1/path", "robot_2/target", "robot_0/frontiers", "links"] {
            assert!(ids.contains(id), "{}: no {id} in {ids:?}", log.display());
        }
        let events = &log_contents.events;
        assert!(events.iter().any(|e| e.starts_with("link up ")), "{events:?}");
        assert!(events.last().unwrap().starts_with("trial finished at step "), "{events:?}");
        let corridors = ids.iter().any(|id| id.starts_with("corridor_"));
        assert_eq!(corridors, r == "mace", "{}: corridors only for MACE", log.display());
        if r == "mace" {
            assert!(events.iter().any(|e| e.contains("scheduled at step")), "{events:?}");
        }
        if r == "rendezvous" {
            assert!(events.iter().any(|e| e.starts_with("team meeting held")), "{events:?}");
        }
    }
    // Metrics at step 0 and after every step.
    let seed0_mace = rows.iter().find(|r| r[1] == "mace" && r[2] == "0").unwrap();
    let steps: usize = seed0_mace[6].parse().unwrap();
    assert_eq!(check_mcap(&out.join("trials/mace-seed0.mcap"), None).counts["/metrics"], steps + 1);

    let summary_out = dir.0.join("summary-log");
    mace_run(&map, &cfg, &summary_out, &["--seeds", "1", "--strategy", "mace", "--log", "summary"]);
    let contents = check_mcap(&summary_out.join("trials/mace-seed0.mcap"), schemas.as_deref());
    let counts = &contents.counts;
    assert!(
        counts.keys().all(|t| !t.starts_with("/robot_") && t != "/map/truth" && t != "/corridors"),
        "no beliefs, plans or corridors: {counts:?}"
    );
    let declared = &contents.declared;
    assert!(
        declared.iter().all(|t| !t.ends_with("/belief") && t != "/map/truth"),
        "issue 14: a summary log declares no grid channel: {declared:?}"
    );
    assert!(counts["/scene"] > 0 && counts["/events"] > 0 && counts["/metrics"] > 0);
    let ids = &contents.scene_ids;
    assert!(ids.contains("robot_0") && ids.contains("links"), "{ids:?}");
    assert!(ids.iter().all(|id| !id.contains('/') && !id.starts_with("corridor_")), "{ids:?}");

    let none_out = dir.0.join("no-log");
    mace_run(
        &map,
        &cfg,
        &none_out,
        &["--seeds", "1", "--log", "none", "--strategy", "opportunistic"],
    );
    assert!(!none_out.join("trials").exists());
    assert_eq!(read_csv(&none_out.join("summary.csv")).1.len(), 1);
    assert!(!none_out.join("windows.csv").exists(), "no windows.csv without windows");
}

/// The paired t interval's upper end of the mean of `d` at 95 % (`t` quantile of the
/// degrees of freedom given), for the gain's verdict by hand.
fn t_upper(d: &[f64], t: f64) -> f64 {
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    mean + t * (var / n).sqrt()
}

#[test]
fn the_default_run_reports_the_bounds_and_the_captured_share() {
    let (dir, map, cfg) = run_fixture("bounds");
    let out = dir.0.join("out");
    let output = mace_run(&map, &cfg, &out, &["--seeds", "10", "--log", "none"]);
    let stdout = text(&output.stdout);
    let (header, rows) = read_csv(&out.join("summary.csv"));
    let steps = |s: &str| -> Vec<f64> {
        rows.iter().filter(|r| r[1] == s).map(|r| r[6].parse().unwrap()).collect()
    };
    let names = ["mace", "rendezvous", "opportunistic", "perfect-comm", "no-comm"];
    for s in names {
        assert_eq!(steps(s).len(), 10, "{s}: the default runs the paper's three and the bounds");
    }
    assert_eq!(header[6], "steps");
    // By hand: share = (mean opp − mean S) / (mean opp − mean perfect), given when the gain's
    // paired t interval (t(9, 0.975) = 2.262157) lies below 0.
    let (opp, perfect) = (steps("opportunistic"), steps("perfect-comm"));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let gain_diffs: Vec<f64> = perfect.iter().zip(&opp).map(|(p, o)| p - o).collect();
    let clear_gain = t_upper(&gain_diffs, 2.262157) < 0.0;
    let (h, agg) = read_csv(&out.join("aggregate.csv"));
    let at = |h: &[String], name: &str| h.iter().position(|x| x == name).unwrap();
    let (hc, comparisons) = read_csv(&out.join("comparisons.csv"));
    assert_eq!(comparisons.len(), 20, "every ordered pair of five strategies");
    for s in ["mace", "rendezvous", "no-comm"] {
        let want = (mean(&opp) - mean(&steps(s))) / (mean(&opp) - mean(&perfect));
        let row = agg.iter().find(|r| r[1] == s).unwrap();
        let cell = &row[at(&h, "captured_share")];
        let c = comparisons.iter().find(|r| r[1] == s && r[2] == "opportunistic").unwrap();
        assert_eq!(&c[at(&hc, "captured_share")], cell, "{s}: the same share in both files");
        if clear_gain {
            let got: f64 = cell.parse().unwrap();
            assert!((got - want).abs() < 1e-9, "{s}: {got} against {want} by hand");
            let lo: f64 = row[at(&h, "captured_share_ci_low")].parse().unwrap();
            let hi: f64 = row[at(&h, "captured_share_ci_high")].parse().unwrap();
            assert!(lo <= got && got <= hi, "{s}: [{lo}, {hi}] holds {got}");
        } else {
            assert_eq!(cell, "", "{s}: no share without a clear gain");
        }
    }
    for s in ["opportunistic", "perfect-comm"] {
        let row = agg.iter().find(|r| r[1] == s).unwrap();
        assert_eq!(row[at(&h, "captured_share")], "", "{s} has no share of its own");
    }
    assert!(stdout.contains("Perfect communication against Opportunistic:"), "{stdout}");
    assert_eq!(stdout.contains("captured share = (T_opportunistic"), clear_gain, "{stdout}");
}

#[test]
fn a_killed_run_resumes_to_the_same_results() {
    let (dir, map, cfg) = run_fixture("resume");
    let killed = dir.0.join("killed");
    let common = ["--seeds", "6", "--threads", "1", "--log", "summary", "--strategy", "paper"];
    let mut args = vec!["run", "--map", path_str(&map), "--config", path_str(&cfg)];
    args.extend_from_slice(&common);
    let mut child = Command::new(env!("CARGO_BIN_EXE_mace"))
        .args(&args)
        .args(["--out", path_str(&killed)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("start mace");
    let summary = killed.join("summary.csv");
    let started = std::time::Instant::now();
    loop {
        let rows = fs::read_to_string(&summary).map_or(0, |t| t.lines().count().saturating_sub(1));
        if rows >= 1 {
            break;
        }
        assert!(child.try_wait().unwrap().is_none(), "mace ended before any trial was recorded");
        assert!(started.elapsed().as_secs() < 60, "no trial finished in a minute");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success(), "the run ended before it was killed; make it longer");
    // Complete rows only: the kill may cut the last one (resume ignores it).
    let written = fs::read_to_string(&summary).unwrap();
    let before = written.matches('\n').count() - 1;
    assert!((1..18).contains(&before), "{before} trials recorded at the kill");

    // The same command plus --resume, on two threads: the thread count may differ, and
    // the final files must still come out in canonical order.
    let mut resume: Vec<&str> = args.iter().map(|a| if *a == "1" { "2" } else { a }).collect();
    assert!(resume.windows(2).any(|w| w == ["--threads", "2"]), "{resume:?}");
    resume.extend(["--out", path_str(&killed), "--resume"]);
    let out = mace(&resume);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(stderr.contains(&format!("{before} of 18 trials done")), "{stderr}");

    let whole = dir.0.join("whole");
    mace_run(&map, &cfg, &whole, &common);
    assert_eq!(reproducible_csvs(&killed), reproducible_csvs(&whole));
    let logs = |d: &Path| {
        let mut names: Vec<String> = fs::read_dir(d.join("trials"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    assert_eq!(logs(&killed), logs(&whole), "every log complete, none left as .part");
    for name in logs(&killed) {
        check_mcap(&killed.join("trials").join(name), None);
    }

    // Resuming a complete run changes nothing and runs nothing.
    let again = mace(&["run", "--out", path_str(&killed), "--resume"]);
    assert_eq!(again.status.code(), Some(0), "{}", text(&again.stderr));
    assert!(text(&again.stderr).contains("18 of 18 trials done, 0 to run"));
    assert_eq!(reproducible_csvs(&killed), reproducible_csvs(&whole));
}

#[test]
fn merged_shards_equal_the_unsharded_run() {
    let (dir, map, cfg) = run_fixture("shards");
    let common = ["--seeds", "3", "--log", "none", "--strategy", "paper"];
    let whole = dir.0.join("whole");
    mace_run(&map, &cfg, &whole, &common);
    let shards: Vec<PathBuf> = (1..=2).map(|k| dir.0.join(format!("shard{k}"))).collect();
    for (k, shard) in shards.iter().enumerate() {
        let spec = format!("{}/2", k + 1);
        let mut extra = common.to_vec();
        extra.extend(["--shard", &spec]);
        mace_run(&map, &cfg, shard, &extra);
    }
    assert_eq!(read_csv(&shards[0].join("summary.csv")).1.len(), 5);
    assert_eq!(read_csv(&shards[1].join("summary.csv")).1.len(), 4);

    let merged = dir.0.join("merged");
    // Given in reverse order: the result is canonical anyway.
    let out =
        mace(&["merge", path_str(&shards[1]), path_str(&shards[0]), "--out", path_str(&merged)]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(reproducible_csvs(&merged), reproducible_csvs(&whole));
    for stem in ["finish_steps_room", "coverage_room"] {
        let a = image::open(merged.join("plots").join(format!("{stem}.png"))).unwrap();
        let b = image::open(whole.join("plots").join(format!("{stem}.png"))).unwrap();
        assert!(a == b, "{stem}.png differs");
    }
    let manifest: serde_yaml::Value =
        serde_yaml::from_str(&fs::read_to_string(merged.join("run.yaml")).unwrap()).unwrap();
    assert_eq!(manifest["trials"], 9);
    assert_eq!(manifest["merged_from"].as_sequence().unwrap().len(), 2);

    // An occupied --out, a missing shard, a repeated shard and a shard of another run are
    // refused.
    let out =
        mace(&["merge", path_str(&shards[0]), path_str(&shards[1]), "--out", path_str(&whole)]);
    assert_bad_input(&out, &["already holds a run", "choose another --out"]);
    assert!(!text(&out.stderr).contains("--resume"), "merge cannot resume");
    let out = mace(&["merge", path_str(&shards[0]), "--out", path_str(&dir.0.join("m1"))]);
    assert_bad_input(&out, &["leave 4 trials", "missing shards: 2/2"]);
    let out = mace(&[
        "merge",
        path_str(&shards[0]),
        path_str(&shards[0]),
        "--out",
        path_str(&dir.0.join("m2")),
    ]);
    assert_bad_input(&out, &["is in both"]);
    let other = dir.0.join("other");
    mace_run(&map, &cfg, &other, &["--seeds", "4", "--log", "none", "--shard", "2/2"]);
    let out = mace(&[
        "merge",
        path_str(&shards[0]),
        path_str(&other),
        "--out",
        path_str(&dir.0.join("m3")),
    ]);
    assert_bad_input(&out, &["not a shard of the same run", "seeds 0..3 vs 0..4"]);
    assert!(!dir.0.join("m1").exists() && !dir.0.join("m2").exists() && !dir.0.join("m3").exists());
}

/// The MACE variants write `windows.csv` rows that reconcile with their summary counters,
/// like the paper's MACE.
#[test]
fn variant_windows_reconcile_with_the_summary() {
    let (dir, map, cfg) = run_fixture("variants");
    let out = dir.0.join("out");
    let strategies = "mace-anchor,mace-partner,mace-frontier,mace-cap,mace-adaptive,mace-value";
    mace_run(&map, &cfg, &out, &["--seeds", "2", "--log", "none", "--strategy", strategies]);
    let outcomes = reconcile_windows(&out);
    for s in strategies.split(',') {
        assert!(outcomes.keys().any(|k| k.starts_with(&format!("{s} "))), "{s}: {outcomes:?}");
    }
}

#[test]
fn thread_count_does_not_change_results() {
    let (dir, map, cfg) = run_fixture("threads");
    let one = dir.0.join("one");
    let two = dir.0.join("two");
    mace_run(&map, &cfg, &one, &["--seeds", "3", "--log", "none", "--threads", "1"]);
    mace_run(&map, &cfg, &two, &["--seeds", "3", "--log", "none", "--threads", "2"]);
    assert_eq!(reproducible_csvs(&one), reproducible_csvs(&two));
    reconcile_windows(&one);
}

#[test]
fn run_bad_input_is_one_line_and_overwrites_nothing() {
    let (dir, map, cfg) = run_fixture("run-bad");
    let fresh = dir.0.join("never");
    let m = path_str(&map);
    let c = path_str(&cfg);
    let f = path_str(&fresh);
    let out = mace(&["run", "--map", "atlantis", "--out", f]);
    assert_bad_input(&out, &["unknown map `atlantis`", "shipped: maze"]);
    let out = mace(&["run", "--map", "no/such/room.map", "--out", f]);
    assert_bad_input(&out, &["no/such/room.map: cannot read"]);
    let typo = dir.file("typo.yaml", "team_size: 3\nlidar_rnage_m: 5\n");
    let out = mace(&["run", "--map", m, "--config", path_str(&typo), "--out", f]);
    assert_bad_input(&out, &[path_str(&typo), "line 2", "lidar_rnage_m"]);
    let range = dir.file("range.yaml", "windows:\n  interval_steps: 10\n  lookahead_steps: 20\n");
    let out = mace(&["run", "--map", m, "--config", path_str(&range), "--out", f]);
    assert_bad_input(&out, &[path_str(&range), "windows.lookahead_steps"]);
    for shard in ["0/3", "4/3", "x"] {
        let out = mace(&["run", "--map", m, "--config", c, "--shard", shard, "--out", f]);
        assert_bad_input(&out, &[&format!("--shard `{shard}`"), "K/N"]);
    }
    let out = mace(&["run", "--map", m, "--strategy", "mace,greedy", "--out", f]);
    assert_bad_input(&out, &["--strategy", "greedy"]);
    let out = mace(&["run", "--map", m, "--seeds", "0", "--out", f]);
    assert_bad_input(&out, &["--seeds must be at least 1"]);
    assert!(!fresh.exists(), "nothing is created for bad input");

    // An --out that holds a run, or anything else, is left alone.
    let taken = dir.0.join("taken");
    mace_run(&map, &cfg, &taken, &["--seeds", "1", "--log", "none"]);
    let snapshot = |d: &Path| {
        let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), fs::read(&p).unwrap()))
            .collect();
        files.sort();
        files
    };
    let before = snapshot(&taken);
    let out = mace(&["run", "--map", m, "--config", c, "--seeds", "1", "--out", path_str(&taken)]);
    assert_bad_input(&out, &["already holds a run", "--resume"]);
    let out = mace(&["run", "--seeds", "2", "--out", path_str(&taken), "--resume"]);
    assert_bad_input(&out, &["--seeds 2 does not match", "--seeds 1"]);
    let out = mace(&["run", "--map", m, "--log", "full", "--out", path_str(&taken), "--resume"]);
    assert_bad_input(&out, &["--log full does not match"]);
    let other_cfg = dir.file("other.yaml", SMALL_CONFIG.replace("team_size: 3", "team_size: 2"));
    let out =
        mace(&["run", "--config", path_str(&other_cfg), "--out", path_str(&taken), "--resume"]);
    assert_bad_input(&out, &["config of map `room`", "does not match"]);
    assert!(snapshot(&taken) == before, "a refused command changed the run directory");

    let cluttered = dir.0.join("cluttered");
    fs::create_dir_all(&cluttered).unwrap();
    fs::write(cluttered.join("notes.txt"), "keep me").unwrap();
    let out = mace(&["run", "--map", m, "--config", c, "--out", path_str(&cluttered)]);
    assert_bad_input(&out, &["is not empty"]);
    let out = mace(&["run", "--out", path_str(&cluttered), "--resume"]);
    assert_bad_input(&out, &["not a mace run directory"]);
    assert_eq!(fs::read_to_string(cluttered.join("notes.txt")).unwrap(), "keep me");
    assert_eq!(fs::read_dir(&cluttered).unwrap().count(), 1);
}

/// `run.yaml` of `dir` as YAML.
fn manifest_yaml(dir: &Path) -> serde_yaml::Value {
    serde_yaml::from_str(&fs::read_to_string(dir.join("run.yaml")).unwrap()).unwrap()
}

/// Issue 14: `--config` is an overlay on the map's own config, `--set` sets single fields,
/// `run.yaml` records the layers, and `--resume` checks them against the record.
#[test]
fn config_overlays_keep_the_maps_own_values() {
    let dir = TempDir::new("overlay");
    let over = dir.file("c.yaml", "team_size: 5\n");
    let out = dir.0.join("run");
    let o = path_str(&out);
    let args = [
        "run",
        "--map",
        "maze",
        "--config",
        path_str(&over),
        "--set",
        "windows.slack_steps=25",
        "--set",
        "max_steps=2",
        "--seeds",
        "1",
        "--strategy",
        "opportunistic",
        "--log",
        "none",
        "--out",
        o,
    ];
    let run = mace(&args);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let m = manifest_yaml(&out);
    let entry = &m["maps"][0];
    let cfg = &entry["config"];
    assert_eq!(cfg["team_size"].as_u64(), Some(5), "the file's field");
    assert_eq!(cfg["windows"]["interval_steps"].as_u64(), Some(450), "configs/maze.yaml's Δc");
    assert_eq!(cfg["windows"]["lookahead_steps"].as_u64(), Some(45));
    assert_eq!(cfg["windows"]["slack_steps"].as_u64(), Some(25), "--set");
    assert_eq!(cfg["max_steps"].as_u64(), Some(2));
    let source = entry["config_source"].as_str().unwrap();
    assert_eq!(
        source,
        format!(
            "configs/maze.yaml (embedded) + {} + --set windows.slack_steps=25 + --set max_steps=2",
            path_str(&over)
        )
    );
    let layers = entry["config_layers"].as_sequence().unwrap();
    assert_eq!(layers.len(), 4);
    assert_eq!(layers[1]["fields"][0].as_str(), Some("team_size"));
    assert_eq!(layers[2]["fields"][0].as_str(), Some("windows.slack_steps"));

    // Resuming with the same layers is the same run; other layers are refused.
    let mut again: Vec<&str> = args.to_vec();
    again.push("--resume");
    let resumed = mace(&again);
    assert_eq!(resumed.status.code(), Some(0), "{}", text(&resumed.stderr));
    assert!(text(&resumed.stderr).contains("1 of 1 trial done, 0 to run"), "{resumed:?}");
    let plain = mace(&["run", "--out", o, "--resume"]);
    assert_eq!(plain.status.code(), Some(0), "{}", text(&plain.stderr));
    let changed = mace(&["run", "--out", o, "--resume", "--set", "max_steps=3"]);
    assert_bad_input(&changed, &["config of map `maze`", "does not match"]);

    // A map without a shipped config keeps its size-scaled values under a one-line file.
    let map = dir.file("room.txt", room_map());
    let scaled = dir.0.join("scaled");
    let run = mace(&[
        "run",
        "--map",
        path_str(&map),
        "--config",
        path_str(&over),
        "--set",
        "max_steps=2",
        "--seeds",
        "1",
        "--strategy",
        "opportunistic",
        "--log",
        "none",
        "--out",
        path_str(&scaled),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let cfg = &manifest_yaml(&scaled)["maps"][0]["config"];
    assert_eq!(cfg["team_size"].as_u64(), Some(5));
    let interval = cfg["windows"]["interval_steps"].as_u64().unwrap();
    assert!(interval < 150, "scaled to a 40 x 30 m map, not the 250 m default: {interval}");
}

/// Issue 14: config errors name the real field and the layer, give a file's line once, and
/// suggest the nearest valid name.
#[test]
fn config_errors_name_the_field_once() {
    let dir = TempDir::new("config-errors");
    let f = path_str(&dir.0.join("never")).to_string();
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "--map", "maze", "--seeds", "1", "--log", "none", "--out", &f];
        args.extend_from_slice(extra);
        mace(&args)
    };
    let typo = dir.file("typo.yaml", "team_size: 3\nlidar_rnage_m: 5\n");
    let out = run(&["--config", path_str(&typo)]);
    assert_bad_input(
        &out,
        &[&format!(
            "{}: line 2, column 1: field `lidar_rnage_m`: unknown field; did you mean \
             `lidar_range_m`?",
            path_str(&typo)
        )],
    );
    let nested = dir.file("nested.yaml", "windows:\n  interval_steps: abc\n");
    let out = run(&["--config", path_str(&nested)]);
    assert_bad_input(&out, &["line 2, column 19: field `windows.interval_steps`: invalid type"]);
    let stderr = text(&out.stderr);
    assert_eq!(stderr.matches("line").count(), 1, "the location once: {stderr}");
    assert!(!stderr.contains("(yaml)"), "{stderr}");
    let out = run(&["--set", "windows.lookahed=5"]);
    assert_bad_input(
        &out,
        &["--set windows.lookahed=5: field `windows.lookahed`", "`windows.lookahead_steps`?"],
    );
    let out = run(&["--set", "lookahead_steps=5"]);
    assert_bad_input(&out, &["did you mean `windows.lookahead_steps`?"]);
    let out = run(&["--set", "team_size=lots"]);
    assert_bad_input(&out, &["--set team_size=lots: field `team_size`", "whole number"]);
    let out = run(&["--set", "windows.interval_steps=40"]);
    assert_bad_input(&out, &["map `maze`", "field `windows.lookahead_steps`", "(40)"]);
    let out = run(&["--set", "comm.model=disk"]);
    assert_bad_input(&out, &["field `comm.range_m`: missing"]);
    let out = run(&["--set", "team_size"]);
    assert_bad_input(&out, &["KEY.PATH=VALUE"]);
    assert!(!dir.0.join("never").exists());
}

/// Issue 14: a lattice coarser than a door leaves the map in pieces; `mace analyze` says so
/// and `G_move` bridges them (the JSON marks the bridge edges, at their path length), and
/// `mace run` notes it before the trials.
#[test]
fn analyze_reports_bridged_components() {
    let dir = TempDir::new("analyze-bridge");
    let mut map = String::new();
    for y in 0..12 {
        for x in 0..31 {
            let wall = x == 0 || y == 0 || x == 30 || y == 11 || (x == 15 && y != 6);
            map.push(if wall { '#' } else { '.' });
        }
        map.push('\n');
    }
    let path = dir.file("door.txt", map);
    let json = dir.0.join("graph.json");
    let out = mace(&[
        "analyze",
        "--map",
        path_str(&path),
        "--spacing-m",
        "5",
        "--graph-out",
        path_str(&json),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let line = stdout.lines().find(|l| l.starts_with("G_move components")).expect(&stdout);
    assert!(line.contains("G_move components   1 (the free space is one area"), "{line}");
    assert!(line.contains("lattice alone: 2 pieces, so bridging added"), "{line}");
    assert!(!stdout.contains("largest component"), "{stdout}");
    let graph: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&json).unwrap()).unwrap();
    let edges = graph["move_edges"].as_array().unwrap();
    let bridges: Vec<&serde_json::Value> = edges.iter().filter(|e| e["bridge"] == true).collect();
    assert!(!bridges.is_empty(), "{edges:?}");
    for b in bridges {
        let (u, v) = (b["u"].as_u64().unwrap() as usize, b["v"].as_u64().unwrap() as usize);
        let cell = |k: usize| graph["vertices"][k]["cell"].as_array().unwrap().clone();
        let (cu, cv) = (cell(u), cell(v));
        let dx = cu[0].as_f64().unwrap() - cv[0].as_f64().unwrap();
        let dy = cu[1].as_f64().unwrap() - cv[1].as_f64().unwrap();
        assert!(b["length_m"].as_f64().unwrap() > dx.hypot(dy), "a bridge bends through the door");
        assert!(b["cfb"].as_f64().is_some(), "the bridged graph is one component");
    }
    let run_out = dir.0.join("run");
    let run = mace(&[
        "run",
        "--map",
        path_str(&path),
        "--set",
        "windows.graph_spacing_m=5",
        "--set",
        "max_steps=1",
        "--seeds",
        "1",
        "--strategy",
        "mace",
        "--log",
        "none",
        "--out",
        path_str(&run_out),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let stderr = text(&run.stderr);
    assert!(
        stderr.contains(
            "door: note: on its own the 5 m planning lattice has 2 pieces for 1 free area"
        ),
        "{stderr}"
    );
}

/// Issue 14: Ctrl-C (SIGINT) says how many trials `summary.csv` keeps and the exact
/// `--resume` command, exits 130, and leaves no partial log behind; the command completes
/// the run.
#[cfg(unix)]
#[test]
fn ctrl_c_reports_what_is_kept_and_how_to_resume() {
    let (dir, map, cfg) = run_fixture("ctrl-c");
    let out = dir.0.join("cut");
    let child = Command::new(env!("CARGO_BIN_EXE_mace"))
        .args(["run", "--map", path_str(&map), "--config", path_str(&cfg)])
        .args(["--seeds", "6", "--threads", "1", "--log", "summary", "--strategy", "paper"])
        .args(["--out", path_str(&out)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start mace");
    let summary = out.join("summary.csv");
    let started = std::time::Instant::now();
    while fs::read_to_string(&summary).map_or(0, |t| t.lines().count()) < 2 {
        assert!(started.elapsed().as_secs() < 60, "no trial finished in a minute");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    assert!(kill.expect("run kill").success());
    let output = child.wait_with_output().unwrap();
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    let rows = fs::read_to_string(&summary).unwrap().lines().count() - 1;
    let last = stderr.lines().last().unwrap_or_default();
    let want = format!("interrupted: summary.csv keeps {rows} of 18 trials in {}", path_str(&out));
    assert!(last.starts_with(&want), "{last:?} vs {want:?}");
    let command = format!("Finish the run with: mace run --resume --out {}", path_str(&out));
    assert!(last.ends_with(&command), "{last}");
    let logs: Vec<String> = fs::read_dir(out.join("trials"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(logs.iter().all(|l| l.ends_with(".mcap")), "partial logs left: {logs:?}");
    assert_eq!(logs.len(), rows, "a complete log for every kept trial");
    let resumed = mace(&["run", "--resume", "--out", path_str(&out)]);
    assert_eq!(resumed.status.code(), Some(0), "{}", text(&resumed.stderr));
    assert_eq!(fs::read_to_string(&summary).unwrap().lines().count(), 19);
}

/// Issue 14: clap's usage errors are one line like every other error (exit 2), near-miss map
/// names get the nearest shipped name, a map named twice is said so, help shows every
/// default, and `vop solve` rounds its figures.
#[test]
fn usage_and_name_errors_are_one_line() {
    let out = mace(&["run", "--map", "maze", "--seeds", "-1"]);
    assert_bad_input(&out, &["'--seeds <N>'", "expected a whole number (0 or more), got `-1`"]);
    let out = mace(&["run", "--map", "maze", "--log", "ful"]);
    assert_bad_input(&out, &["invalid value 'ful'", "none, summary, full", "similar value exists"]);
    let out = mace(&["analyze"]);
    assert_bad_input(&out, &["required arguments were not provided: --map <NAME|PATH>"]);
    let out = mace(&["maps", "extra"]);
    assert_bad_input(&out, &["unexpected argument 'extra'", "usage: mace maps"]);
    let out = mace(&["run", "--map", "maez"]);
    assert_bad_input(&out, &["unknown map `maez`: did you mean `maze`?"]);
    let out = mace(&["run", "--map", "maze,maze"]);
    assert_bad_input(&out, &["--map names `maze` twice"]);
    assert!(!text(&out.stderr).contains("rename"), "{}", text(&out.stderr));
    let dir = TempDir::new("same-stem");
    fs::create_dir_all(dir.0.join("a")).unwrap();
    let a = dir.file("a/room.txt", room_map());
    let b = dir.file("room.txt", room_map());
    let out = mace(&["run", "--map", &format!("{},{}", path_str(&a), path_str(&b))]);
    assert_bad_input(&out, &["are both named `room`", "rename or copy one of the files"]);

    let help = mace(&["--help"]);
    assert_eq!(help.status.code(), Some(0));
    assert!(text(&help.stdout).contains("`mace map generate`"), "{}", text(&help.stdout));
    for (args, option) in [
        (&["analyze", "--help"][..], "--spacing-m <M>"),
        (&["analyze", "--help"][..], "--config <FILE>"),
        (&["analyze", "--help"][..], "--graph-out <PATH>"),
        (&["run", "--help"][..], "--set <KEY.PATH=VALUE>"),
        (&["run", "--help"][..], "--config <FILE>"),
        (&["run", "--help"][..], "--threads <N>"),
        (&["vop", "solve", "--help"][..], "--max-sinks <N>"),
        (&["vop", "solve", "--help"][..], "--slack <LENGTH>"),
        (&["map", "generate", "--help"][..], "--width-m <M>"),
        (&["experiment", "--help"][..], "--seeds <N>"),
        (&["experiment", "--help"][..], "--seed-base <S>"),
        (&["experiment", "--help"][..], "--threads <N>"),
    ] {
        let out = mace(args);
        assert_eq!(out.status.code(), Some(0));
        // clap wraps long help; an option's text runs to the next option line.
        let help = text(&out.stdout);
        let from = help.find(option).unwrap_or_else(|| panic!("{args:?} lacks {option}: {help}"));
        let rest = &help[from + option.len()..];
        let end = rest.find("\n  -").unwrap_or(rest.len());
        assert!(rest[..end].contains("[default: "), "{args:?} {option}: {}", &rest[..end]);
    }

    let example =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/vop_example.json");
    let out = mace(&["vop", "solve", path_str(&example)]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let length = stdout.lines().find(|l| l.starts_with("length")).expect(&stdout);
    let value = length.split_whitespace().nth(1).unwrap();
    assert!(value.split('.').nth(1).is_none_or(|d| d.len() <= 2), "{length}");
}

/// Issue 14: map_server requires `origin: [x, y, yaw]`; a two-value origin is refused with
/// one line that says how to fix it, by every command that loads maps.
#[test]
fn ros_origin_needs_three_values() {
    let dir = TempDir::new("ros-origin");
    dir.file("room.pgm", "P2\n3 1\n255\n254 254 254\n");
    let yaml = dir.file(
        "room.yaml",
        ROS_YAML.replace("IMAGE", "room.pgm").replace("[-1.0, 2.0, 0.0]", "[0.0, 0.0]"),
    );
    let out = mace(&["map", "show", "--map", path_str(&yaml), "--png", "unused.png"]);
    assert_bad_input(&out, &[path_str(&yaml), "field `origin`: expected [x, y, yaw]", "add 0.0"]);
    let out = mace(&["analyze", "--map", path_str(&yaml)]);
    assert_bad_input(&out, &["field `origin`"]);
}

/// Issue 14: `map generate --generator tunnels_modified` refused every size below the
/// shipped one; its parameters now scale with the area.
#[test]
fn map_generate_scales_tunnels_modified_down() {
    let dir = TempDir::new("generate-small");
    for (w, h) in [("150", "110"), ("182", "118")] {
        let path = dir.0.join(format!("t{w}.map"));
        let out = mace(&[
            "map",
            "generate",
            "--generator",
            "tunnels_modified",
            "--width-m",
            w,
            "--height-m",
            h,
            "--out",
            path_str(&path),
        ]);
        assert_eq!(out.status.code(), Some(0), "{w} x {h}: {}", text(&out.stderr));
        let head = format!("type octile\nheight {h}\nwidth {w}\n");
        assert!(fs::read_to_string(&path).unwrap().starts_with(&head));
    }
}

/// Two rooms joined by a one-cell door in a wall of 1 m cells: at 2 m per cell the door's
/// coarse cell also covers wall, so the run warns that the free area split, records the
/// resampling in run.yaml, and still runs on the coarse map. A cell size finer than the map
/// is refused.
#[test]
fn cell_size_resamples_and_warns_when_a_passage_closes() {
    let dir = TempDir::new("cell-size");
    let map = dir.file(
        "rooms.txt",
        "############\n#....#.....#\n#....#.....#\n#..........#\n#....#.....#\n#....#.....#\n\
         #....#.....#\n############\n",
    );
    let cfg = dir.file("small.yaml", SMALL_CONFIG);
    let out = dir.0.join("run");
    let extra =
        ["--seeds", "1", "--strategy", "opportunistic", "--log", "none", "--cell-size", "2"];
    let output = mace_run(&map, &cfg, &out, &extra);
    let stderr = text(&output.stderr);
    assert!(
        stderr.contains("rooms: warning: at 2 m per cell the map has 2 free areas instead of 1"),
        "{stderr}"
    );
    let manifest = fs::read_to_string(out.join("run.yaml")).unwrap();
    assert!(
        manifest.contains("resampled from 12 x 8 cells of 1 m to 6 x 4 cells of 2 m"),
        "{manifest}"
    );
    assert!(manifest.contains("cell_size_m: 2.0"), "{manifest}");
    assert!(manifest.contains("resolution_m: 2.0"), "{manifest}");

    // The same map at its own resolution: no warning, no resampling.
    let out1 = dir.0.join("run1");
    let extra =
        ["--seeds", "1", "--strategy", "opportunistic", "--log", "none", "--cell-size", "1"];
    let output = mace_run(&map, &cfg, &out1, &extra);
    assert!(!text(&output.stderr).contains("warning"), "{}", text(&output.stderr));
    assert!(!fs::read_to_string(out1.join("run.yaml")).unwrap().contains("resampled"));

    let finer = mace(&[
        "run",
        "--map",
        path_str(&map),
        "--cell-size",
        "0.5",
        "--out",
        path_str(&dir.0.join("run2")),
    ]);
    assert_bad_input(&finer, &["cell size 0.5 m is finer than the map's own 1 m"]);
}

/// A 0.05 m ROS room without a config: the defaults plan within a radius and cast gains on
/// blocks of cells, and run.yaml says so; `--exact` turns both off, after `--set`. Both
/// runs finish the room.
#[test]
fn exact_turns_off_the_fine_map_approximations() {
    let dir = TempDir::new("exact");
    // 80 x 40 cells of 0.05 m (4 m x 2 m): free inside a one-cell wall.
    let (w, h) = (80, 40);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    for y in 0..h {
        for x in 0..w {
            let wall = x == 0 || y == 0 || x == w - 1 || y == h - 1;
            pgm.push(if wall { 0 } else { 254 });
        }
    }
    dir.file("room.pgm", pgm);
    let yaml = dir.file("room.yaml", ROS_YAML.replace("IMAGE", "room.pgm"));
    let run = |name: &str, extra: &[&str]| {
        let out = dir.0.join(name);
        let mut args = vec!["run", "--map", path_str(&yaml), "--seeds", "1"];
        args.extend(["--strategy", "opportunistic", "--log", "none", "--out", path_str(&out)]);
        args.extend(extra);
        let output = mace(&args);
        assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
        let summary = fs::read_to_string(out.join("summary.csv")).unwrap();
        assert!(summary.lines().nth(1).unwrap().contains(",true,"), "{summary}");
        fs::read_to_string(out.join("run.yaml")).unwrap()
    };
    // Gain range 60 cells (3 m, the reference's cell count) / 30 blocks: blocks of 2 cells.
    let defaults = run("defaults", &[]);
    assert!(defaults.contains("gain_cell_m: 0.1\n"), "{defaults}");
    assert!(defaults.contains("plan_radius_m: 6.0\n"), "{defaults}");
    let exact = run("exact", &["--set", "gain_cell_m=0.3", "--exact"]);
    assert!(exact.contains("gain_cell_m: 0.0\n"), "{exact}");
    assert!(exact.contains("plan_radius_m: 0.0\n"), "{exact}");
}
