//! End-to-end tests of `mace tune` on a small room with short ranges (trials of about a
//! hundred steps, fast in debug builds): the files it writes, that its trials are
//! `mace run`'s, that `tuned.yaml` is a `mace run --config` overlay, `--resume`, the exit
//! status when nothing is active, and one-line bad-input errors.
//!
//! `tune_maze_small_grid_reproduces_the_documented_choice` runs the maze and is ignored in
//! debug; run it with `cargo test --release -p mace-cli -- --ignored tune_maze`.

mod common;
use common::{SMALL_CONFIG, TempDir, mace, room_map, text};
use std::fs;
use std::path::Path;
use std::process::Output;

/// A temp dir with `room.txt` and `small.yaml`.
fn fixture(tag: &str) -> TempDir {
    let dir = TempDir::new(tag);
    dir.file("room.txt", room_map());
    dir.file("small.yaml", SMALL_CONFIG);
    dir
}

/// `mace tune --map room.txt --config small.yaml --out OUT` plus `extra`.
fn tune(dir: &TempDir, out: &str, extra: &[&str]) -> Output {
    let (map, cfg, out) = (dir.path("room.txt"), dir.path("small.yaml"), dir.path(out));
    let mut args = vec!["tune", "--map", &map, "--config", &cfg, "--out", &out];
    args.extend_from_slice(extra);
    mace(&args)
}

fn assert_status(out: &Output, code: i32) {
    assert_eq!(out.status.code(), Some(code), "stderr: {}", text(&out.stderr));
    assert!(!text(&out.stderr).contains("panicked"), "{}", text(&out.stderr));
}

/// `path` as header and rows.
fn read_csv(path: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r.records().map(|rec| rec.unwrap().iter().map(str::to_string).collect()).collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"))
}

/// One stage, `Δc` 40, `δ` ∈ {6, 12}, `missed_limit` 2, seeds 100 and 101: both active in
/// the room, 40/6 the faster.
const ONE_STAGE: [&str; 12] = [
    "--stages",
    "1",
    "--interval",
    "40",
    "--lookahead-frac",
    "0.15,0.3",
    "--missed-limit",
    "2",
    "--seeds",
    "2",
    "--threads",
    "2",
];

#[test]
fn tune_writes_every_file_and_its_trials_are_mace_runs() {
    let dir = fixture("files");
    let docs = dir.path("docs");
    let mut extra = ONE_STAGE.to_vec();
    extra.extend(["--docs", &docs]);
    let out = tune(&dir, "t", &extra);
    assert_status(&out, 0);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("room mace: Δc 40 δ 6 missed_limit 2 (stage 1, seeds 100–101"),
        "{stdout}"
    );
    for f in ["tune.yaml", "trials.csv", "tuning.csv", "tuning.md", "tuned.yaml"] {
        assert!(dir.0.join("t").join(f).is_file(), "{f} missing");
    }
    // tuning.csv: both configurations, one chosen, with the reference.
    let (h, rows) = read_csv(&dir.path("t/tuning.csv"));
    assert_eq!(rows.len(), 2);
    let get = |r: &Vec<String>, c: &str| r[column(&h, c)].clone();
    let lookaheads: Vec<String> = rows.iter().map(|r| get(r, "lookahead_steps")).collect();
    assert_eq!(lookaheads, ["6", "12"]);
    let chosen: Vec<String> = rows.iter().map(|r| get(r, "chosen")).collect();
    assert_eq!(chosen, ["true", "false"]);
    assert!(rows.iter().all(|r| get(r, "active") == "true" && get(r, "seeds") == "2"));
    assert!(!get(&rows[0], "opportunistic_mean_finish_steps").is_empty());
    // trials.csv: 2 configurations x 2 seeds plus Opportunistic on the 2 seeds.
    let (th, trials) = read_csv(&dir.path("t/trials.csv"));
    assert_eq!(trials.len(), 6);
    // A tune trial is the `mace run` trial of the same config and seed.
    let row = trials
        .iter()
        .find(|r| r[column(&th, "strategy")] == "mace" && r[column(&th, "lookahead_steps")] == "6")
        .expect("a mace trial at δ 6");
    let seed = row[column(&th, "seed")].clone();
    let (map, cfg, run_dir) = (dir.path("room.txt"), dir.path("small.yaml"), dir.path("r"));
    let out = mace(&[
        "run",
        "--map",
        &map,
        "--config",
        &cfg,
        "--set",
        "windows.interval_steps=40",
        "--set",
        "windows.lookahead_steps=6",
        "--set",
        "windows.missed_limit=2",
        "--strategy",
        "mace",
        "--seeds",
        "1",
        "--seed-base",
        &seed,
        "--log",
        "none",
        "--out",
        &run_dir,
    ]);
    assert_status(&out, 0);
    let (sh, summary) = read_csv(&dir.path("r/summary.csv"));
    for c in ["steps", "finished", "windows_attended", "windows_scheduled", "forced_rendezvous"] {
        assert_eq!(summary[0][column(&sh, c)], row[column(&th, c)], "{c}");
    }
    // tuning.md and the docs page.
    let md = fs::read_to_string(dir.0.join("t/tuning.md")).unwrap();
    assert!(md.contains("| 1 | 100–101 | 40 | 6 | 2 |"), "{md}");
    assert!(md.contains("**(chosen)**"), "{md}");
    let page = fs::read_to_string(dir.0.join("docs/tuning.md")).unwrap();
    for want in [
        "## What was tuned and why",
        "**Selection rule.**",
        "## Every configuration tried",
        "### room",
    ] {
        assert!(page.contains(want), "docs page lacks {want}");
    }
}

#[test]
fn tuned_yaml_is_an_overlay_mace_run_accepts() {
    let dir = fixture("overlay");
    assert_status(&tune(&dir, "t", &ONE_STAGE), 0);
    let overlay = fs::read_to_string(dir.0.join("t/tuned.yaml")).unwrap();
    assert!(overlay.starts_with("# Chosen by `mace tune` for map `room`"), "{overlay}");
    assert!(overlay.contains("seeds 100–101"), "{overlay}");
    let yaml: serde_yaml::Value = serde_yaml::from_str(&overlay).unwrap();
    let fields: Vec<&str> =
        yaml["windows"].as_mapping().unwrap().keys().map(|k| k.as_str().unwrap()).collect();
    assert_eq!(fields, ["interval_steps", "lookahead_steps", "missed_limit"]);
    assert_eq!(yaml.as_mapping().unwrap().len(), 1, "only `windows:`");
    // `mace run --config tuned.yaml`: the three fields win, the rest is the map's own.
    let (map, cfg, run_dir) = (dir.path("room.txt"), dir.path("t/tuned.yaml"), dir.path("r"));
    let out = mace(&[
        "run",
        "--map",
        &map,
        "--config",
        &cfg,
        "--strategy",
        "mace",
        "--seeds",
        "1",
        "--log",
        "none",
        "--out",
        &run_dir,
    ]);
    assert_status(&out, 0);
    let manifest: serde_yaml::Value =
        serde_yaml::from_str(&fs::read_to_string(dir.0.join("r/run.yaml")).unwrap()).unwrap();
    let w = &manifest["maps"][0]["config"]["windows"];
    assert_eq!(w["interval_steps"].as_u64(), Some(40));
    assert_eq!(w["lookahead_steps"].as_u64(), Some(6));
    assert_eq!(w["missed_limit"].as_u64(), Some(2));
    let layers = &manifest["maps"][0]["config_layers"][1]["fields"];
    assert_eq!(layers.as_sequence().map(Vec::len), Some(3));
}

#[test]
fn tune_resumes_without_rerunning_done_trials() {
    let dir = fixture("resume");
    // Two stages on 2 seeds (stage 1 on 1), threads 2.
    let args = [
        "--interval",
        "40",
        "--lookahead-frac",
        "0.15,0.3",
        "--missed-limit",
        "2",
        "--seeds",
        "2",
        "--screen-seeds",
        "1",
    ];
    let mut first = args.to_vec();
    first.extend(["--threads", "2"]);
    assert_status(&tune(&dir, "t", &first), 0);
    let files = ["trials.csv", "tuning.csv", "tuning.md", "tuned.yaml"];
    let before: Vec<String> =
        files.iter().map(|f| fs::read_to_string(dir.0.join("t").join(f)).unwrap()).collect();
    // Interrupted after three trials, the fourth half written, nothing else kept.
    let trials = &before[0];
    let kept: Vec<&str> = trials.lines().take(4).collect();
    let cut = format!("{}\n{}", kept.join("\n"), &trials.lines().nth(4).unwrap()[..5]);
    fs::write(dir.0.join("t/trials.csv"), cut).unwrap();
    for f in &files[1..] {
        fs::remove_file(dir.0.join("t").join(f)).unwrap();
    }
    // Without --resume the directory is refused; with other parameters too.
    let again = tune(&dir, "t", &first);
    assert_status(&again, 2);
    assert!(text(&again.stderr).contains("add --resume"), "{}", text(&again.stderr));
    let mut other = first.clone();
    other.extend(["--resume", "--no-reference"]);
    let out = tune(&dir, "t", &other);
    assert_status(&out, 2);
    assert!(text(&out.stderr).contains("`reference` differs"), "{}", text(&out.stderr));
    // The same arguments, one thread: the three trials are not run again, and every file
    // comes out as before.
    let mut resumed = args.to_vec();
    resumed.extend(["--threads", "1", "--resume"]);
    let out = tune(&dir, "t", &resumed);
    assert_status(&out, 0);
    let stderr = text(&out.stderr);
    assert!(stderr.contains("3 trials already in trials.csv"), "{stderr}");
    let ran: usize = stderr
        .lines()
        .filter_map(|l| {
            l.split_once(" trials to run (").or_else(|| l.split_once(" trial to run ("))
        })
        .map(|(a, _)| a.rsplit(' ').next().unwrap().parse::<usize>().unwrap())
        .sum();
    let total = before[0].lines().count() - 1;
    assert_eq!(ran, total - 3, "{stderr}");
    for (f, want) in files.iter().zip(&before) {
        let got = fs::read_to_string(dir.0.join("t").join(f)).unwrap();
        let strip = |s: &str| {
            s.lines().filter(|l| !l.starts_with("Made by")).collect::<Vec<_>>().join("\n")
        };
        assert_eq!(strip(&got), strip(want), "{f} differs after the resume");
    }
}

#[test]
fn tune_with_no_active_configuration_chooses_nothing() {
    let dir = fixture("inactive");
    // Δc 120 in the room: the team finishes before a window is attended.
    let out = tune(
        &dir,
        "t",
        &[
            "--stages",
            "1",
            "--interval",
            "120",
            "--lookahead-frac",
            "0.15",
            "--missed-limit",
            "2",
            "--seeds",
            "2",
            "--no-reference",
        ],
    );
    assert_status(&out, 3);
    assert!(
        text(&out.stdout)
            .contains("room mace: nothing chosen: no configuration of stage 1 was active")
    );
    assert!(text(&out.stderr).contains("warning: nothing chosen for room mace"));
    assert!(!dir.0.join("t/tuned.yaml").exists());
    let md = fs::read_to_string(dir.0.join("t/tuning.md")).unwrap();
    assert!(md.contains("**Nothing chosen**"), "{md}");
    assert!(!md.contains("vs Opportunistic |"), "no reference column without the reference");
    let (h, rows) = read_csv(&dir.path("t/tuning.csv"));
    assert_eq!(rows[0][column(&h, "active")], "false");
    assert_eq!(rows[0][column(&h, "chosen")], "false");
}

/// Asserts `out` failed as bad input with one stderr line containing every `want`.
fn assert_bad_input(out: &Output, wants: &[&str]) {
    assert_status(out, 2);
    let stderr = text(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "want one line, got {stderr:?}");
    for want in wants {
        assert!(lines[0].contains(want), "{stderr:?} lacks {want:?}");
    }
}

#[test]
fn tune_bad_input_is_one_line_and_writes_nothing() {
    let dir = fixture("bad");
    let out_dir = dir.path("t");
    let bad = |extra: &[&str], wants: &[&str]| {
        assert_bad_input(&tune(&dir, "t", extra), wants);
        assert!(!Path::new(&out_dir).exists(), "{extra:?} created --out");
    };
    bad(
        &["--seed-base", "90"],
        &["tuning seeds 90–109 overlap the reported seeds 0–99", "--allow-reported-seeds"],
    );
    bad(&["--lookahead-frac", "0.15,1.5"], &["--lookahead-frac", "`1.5` is not in (0, 1]"]);
    bad(&["--lookahead-frac", "x"], &["--lookahead-frac", "`x`"]);
    bad(&["--interval", "0,40"], &["--interval", "at least 1"]);
    bad(&["--interval", "40", "--lookahead", "50"], &["--lookahead 50 exceeds --interval 40"]);
    bad(
        &["--interval", "40", "--lookahead", "5", "--lookahead-frac", "0.1"],
        &["cannot be used with"],
    );
    bad(&["--strategy", "rendezvous"], &["--strategy rendezvous", "MACE's window parameters"]);
    bad(&["--strategy", "nope"], &["--strategy"]);
    bad(&["--seeds", "0"], &["--seeds must be at least 1"]);
    bad(&["--screen-seeds", "30"], &["--screen-seeds 30"]);
    bad(&["--stages", "3"], &["--stages"]);
    bad(&["--set", "windows.lookahed=3"], &["windows.lookahead_steps"]);
    let out = mace(&["tune", "--map", "nosuchmap", "--out", &out_dir]);
    assert_bad_input(&out, &["nosuchmap"]);
    assert!(!Path::new(&out_dir).exists());
    // --resume of a directory that holds no tune.
    let out = tune(&dir, "t", &["--resume"]);
    assert_bad_input(&out, &["--resume", "tune.yaml"]);
    // Overlapping seeds run when insisted on, with a warning.
    let out = tune(
        &dir,
        "t",
        &[
            "--seed-base",
            "99",
            "--allow-reported-seeds",
            "--stages",
            "1",
            "--interval",
            "40",
            "--lookahead-frac",
            "0.15",
            "--missed-limit",
            "2",
            "--seeds",
            "1",
            "--no-reference",
        ],
    );
    // (One trial: the rule may find it inactive, exit 3; it ran.)
    assert!(matches!(out.status.code(), Some(0 | 3)), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("warning: tuning seeds 99 overlap the reported seeds"));
}

/// The maze on a small grid around docs/tuning.md's choice, with the 20 tuning seeds (160
/// MACE trials and 20 Opportunistic; about four minutes in a release build on two busy
/// cores): `cargo test --release -p mace-cli -- --ignored tune_maze`.
///
/// Its rows are `mace run`'s trials with the shipped config, whose window fields the grid
/// replaces: the rule picks docs/tuning.md's maze choice (`Δc` 450, `δ` 45, `missed_limit`
/// 4, mean 2842, what `mace tune --map maze,tunnels,tunnels_modified,urban` chose in two
/// stages), Opportunistic has its mean (2977), and the values the maze was tuned to by hand
/// before `mace tune` existed (450, 68, 2) have their mean on the current code (3035).
#[test]
#[ignore = "runs 180 maze trials; use a release build: cargo test --release -p mace-cli -- --ignored tune_maze"]
fn tune_maze_small_grid() {
    let dir = TempDir::new("maze");
    let out_dir = dir.path("t");
    let out = mace(&[
        "tune",
        "--map",
        "maze",
        "--out",
        &out_dir,
        "--stages",
        "1",
        "--interval",
        "450,600",
        "--lookahead-frac",
        "0.1,0.15",
        "--missed-limit",
        "2,4",
        "--seeds",
        "20",
    ]);
    assert_status(&out, 0);
    println!("{}", fs::read_to_string(dir.0.join("t/tuning.md")).unwrap());
    let (h, rows) = read_csv(&dir.path("t/tuning.csv"));
    assert_eq!(rows.len(), 8);
    let get = |r: &Vec<String>, c: &str| r[column(&h, c)].clone();
    let row = |v: (&str, &str, &str)| {
        rows.iter()
            .find(|r| {
                (get(r, "interval_steps"), get(r, "lookahead_steps"), get(r, "missed_limit"))
                    == (v.0.into(), v.1.into(), v.2.into())
            })
            .unwrap_or_else(|| panic!("row {v:?}"))
    };
    let mean = |r: &Vec<String>, c: &str| get(r, c).parse::<f64>().unwrap().round();
    let documented = row(("450", "45", "4"));
    assert_eq!(mean(documented, "mean_finish_steps"), 2842.0, "docs/tuning.md's maze choice");
    assert_eq!(mean(documented, "opportunistic_mean_finish_steps"), 2977.0, "Opportunistic");
    assert_eq!(mean(row(("450", "68", "2")), "mean_finish_steps"), 3035.0, "the hand-tuned values");
    let yaml: serde_yaml::Value =
        serde_yaml::from_str(&fs::read_to_string(dir.0.join("t/tuned.yaml")).unwrap()).unwrap();
    let w = &yaml["windows"];
    assert_eq!(
        (w["interval_steps"].as_u64(), w["lookahead_steps"].as_u64(), w["missed_limit"].as_u64()),
        (Some(450), Some(45), Some(4)),
        "docs/tuning.md's maze choice"
    );
}
