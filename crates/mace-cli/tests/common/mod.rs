//! What the `mace` binary's integration tests share: temp folders, running the binary, and
//! the small room and config whose trials take a few hundred steps in a debug build.
#![allow(dead_code)] // each test crate uses its own part

use std::fs;
use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A temp folder removed when dropped.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("mace-cli-{tag}-{}-{n}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("create temp dir");
        Self(dir)
    }

    pub fn file(&self, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
        let path = self.0.join(name);
        fs::write(&path, contents).expect("write temp file");
        path
    }

    /// `name` inside the folder, as a string for an argument.
    pub fn path(&self, name: &str) -> String {
        self.0.join(name).to_str().expect("UTF-8 temp path").to_string()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

pub fn mace(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mace")).args(args).output().expect("run mace")
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Four rooms joined by doors, 40 x 30 cells.
pub fn room_map() -> String {
    let (w, h) = (40, 30);
    let mut text = String::new();
    for y in 0..h {
        for x in 0..w {
            let wall = x == 0
                || x == w - 1
                || y == 0
                || y == h - 1
                || (x == 20 && !(13..=16).contains(&y))
                || (y == 15 && x < 20 && !(8..=11).contains(&x))
                || (y == 10 && x > 20 && !(30..=33).contains(&x));
            text.push(if wall { '#' } else { '.' });
        }
        text.push('\n');
    }
    text
}

/// Short sensing and communication ranges and short windows, so trials take a few dozen to
/// a few hundred steps and every strategy schedules something.
pub const SMALL_CONFIG: &str = "team_size: 3\nlidar_range_m: 8.0\ngain_range_m: 6.0\n\
    comm:\n  model: line_of_sight\n  range_m: 10.0\nmax_steps: 3000\n\
    windows:\n  interval_steps: 40\n  lookahead_steps: 15\n  slack_steps: 5\n  wait_steps: 5\n\
    \x20 forced_wait_steps: 20\n  meeting_timeout_steps: 20\n  graph_spacing_m: 3.0\n\
    exploration:\n  region_radius_m: 8.0\n  region_done_radius_m: 6.0\n  map_change_cells: 40\n";
