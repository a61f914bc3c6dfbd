//! End-to-end tests of the `mace` binary: exit statuses, one-line error reports naming the
//! file and the problem, and the outputs of `maps`, `map show` and `scen`.
//!
//! Malformed inputs are written to a fresh folder under the system temp dir. Tests that use
//! the public benchmark files in `../shared/maps/` skip (with a printed reason) when that
//! folder is absent, unless `MACE_REQUIRE_SHARED=1`.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A temp folder removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("mace-cli-{tag}-{}-{n}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("create temp dir");
        Self(dir)
    }

    fn file(&self, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
        let path = self.0.join(name);
        fs::write(&path, contents).expect("write temp file");
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

fn mace(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mace")).args(args).output().expect("run mace")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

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
