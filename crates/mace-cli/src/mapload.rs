//! Resolves a `--map NAME|PATH` argument into a loaded ground truth: a MovingAI `.map`, a ROS
//! map_server `.yaml`/`.yml` (plus the image it names, relative to the YAML's folder), an
//! ASCII fixture `.txt`, or the name of a map shipped in the binary. All file reading for
//! maps happens here; parsing is `mace_core::formats`. Every error names the file.
//!
//! The argument is a path when it ends in one of those extensions (any case) or contains a
//! path separator; otherwise it is a shipped name. A shipped name wins over a file of the
//! same name without extension.

use crate::error::{BadInputExt, bad_input};
use crate::shipped::{self, ShippedMap};
use anyhow::Context as _;
use mace_core::formats::{ascii, movingai, ros};
use mace_core::{Cell, TruthGrid};
use std::fs;
use std::path::{Path, PathBuf};

/// A map ready to use, with where it came from.
#[derive(Debug, Clone)]
pub struct LoadedMap {
    /// Short name for output: the shipped name or the file stem.
    pub name: String,
    /// The ground truth.
    pub truth: TruthGrid,
    /// Where the map came from.
    pub source: MapSource,
}

/// Where a [`LoadedMap`] came from, with what its format carries beyond the grid.
#[derive(Debug, Clone)]
pub enum MapSource {
    /// Embedded in the binary.
    Shipped,
    /// A MovingAI `.map` file.
    MovingAi {
        /// The file.
        path: PathBuf,
    },
    /// A ROS map_server map.
    Ros {
        /// The YAML file.
        yaml: PathBuf,
        /// The image file it names, resolved against the YAML's folder.
        image: PathBuf,
        /// The parsed metadata (thresholds, mode, origin yaw).
        meta: ros::RosMapMeta,
    },
    /// Another source, resampled to a coarser cell size (`--cell-size`).
    Resampled {
        /// Where the fine map came from.
        from: Box<MapSource>,
        /// What was done: sizes, resolutions, free areas before and after.
        note: String,
    },
    /// An ASCII fixture.
    Ascii {
        /// The file.
        path: PathBuf,
        /// Its markers in reading order.
        markers: Vec<(char, Cell)>,
    },
}

impl MapSource {
    /// Whether the map is a shipped one (resampled or not).
    pub fn is_shipped(&self) -> bool {
        match self {
            MapSource::Shipped => true,
            MapSource::Resampled { from, .. } => from.is_shipped(),
            _ => false,
        }
    }

    /// One phrase for reports, e.g. "ROS map maps/depot.yaml + maps/depot.pgm".
    pub fn describe(&self) -> String {
        match self {
            MapSource::Shipped => "shipped map".to_string(),
            MapSource::MovingAi { path } => format!("MovingAI map {}", path.display()),
            MapSource::Ros { yaml, image, meta } => {
                let yaw = if meta.origin_yaw_rad == 0.0 {
                    String::new()
                } else {
                    format!(", origin yaw {} rad not applied", meta.origin_yaw_rad)
                };
                format!("ROS map {} + {}{yaw}", yaml.display(), image.display())
            }
            MapSource::Ascii { path, markers } => {
                format!("ASCII map {} with {} markers", path.display(), markers.len())
            }
            MapSource::Resampled { from, note } => format!("{}, {note}", from.describe()),
        }
    }
}

/// The map file kinds this loader reads, by extension.
const KINDS: &str = ".map (MovingAI), .yaml/.yml (ROS map_server) or .txt (ASCII)";

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    MovingAi,
    Ros,
    Ascii,
}

fn kind_of(path: &Path) -> Option<Kind> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "map" => Some(Kind::MovingAi),
        "yaml" | "yml" => Some(Kind::Ros),
        "txt" => Some(Kind::Ascii),
        _ => None,
    }
}

/// Loads the map `spec` names, looking names up in [`shipped::SHIPPED`].
///
/// # Errors
/// Bad input (exit 2) for an unreadable or malformed file, a path of unknown type or an
/// unknown name (the message lists the shipped names); internal failure for a shipped map
/// that does not parse.
pub fn load(spec: &str) -> anyhow::Result<LoadedMap> {
    load_with(spec, shipped::SHIPPED)
}

/// [`load`] with an explicit table of shipped maps (tests use their own).
pub fn load_with(spec: &str, table: &[ShippedMap]) -> anyhow::Result<LoadedMap> {
    if spec.trim().is_empty() {
        return Err(bad_input(
            "--map: an empty map name (two commas in a row, or one at the start or end?)",
        ));
    }
    let path = Path::new(spec);
    // `--map maze.map` with no such file: the shipped map is named without an extension.
    if kind_of(path).is_some()
        && !path.exists()
        && let Some(stem) = path.file_stem().and_then(|s| s.to_str())
        && !spec.contains(['/', '\\'])
        && let Some(m) = shipped::find_in(table, stem)
    {
        return Err(bad_input(format!(
            "{spec}: no such file; the shipped map is `--map {}`, without an extension",
            m.name
        )));
    }
    let looks_like_path = kind_of(path).is_some() || spec.contains(['/', '\\']);
    if !looks_like_path {
        if let Some(m) = shipped::find_in(table, spec) {
            let truth =
                m.parse().with_context(|| format!("shipped map `{}` is corrupt", m.name))?;
            return Ok(LoadedMap { name: m.name.to_string(), truth, source: MapSource::Shipped });
        }
        if !path.is_file() {
            let hint = shipped::nearest_in(table, spec)
                .map(|m| format!("did you mean `{}`? ", m.name))
                .unwrap_or_default();
            return Err(bad_input(format!(
                "unknown map `{spec}`: {hint}not a shipped map (shipped: {}) nor a path to a \
                 {KINDS} file",
                shipped::names_in(table)
            )));
        }
    }
    load_path(path)
}

/// Loads a map file, choosing the format by extension.
///
/// # Errors
/// Bad input naming the file: unknown extension, unreadable, malformed (the parser's line
/// or field), or a ROS image that is missing or undecodable.
pub fn load_path(path: &Path) -> anyhow::Result<LoadedMap> {
    let shown = path.display();
    let Some(kind) = kind_of(path) else {
        return Err(bad_input(format!("{shown}: unknown map file type, expected {KINDS}")));
    };
    let name = path.file_stem().map_or_else(|| shown.to_string(), |s| s.to_string_lossy().into());
    let text = fs::read_to_string(path).bad_input(|| format!("{shown}: cannot read"))?;
    let (truth, source) = match kind {
        Kind::MovingAi => {
            let truth = movingai::parse(&text).bad_input(|| shown.to_string())?;
            (truth, MapSource::MovingAi { path: path.to_path_buf() })
        }
        Kind::Ascii => {
            let map = ascii::parse(&text).bad_input(|| shown.to_string())?;
            (map.truth, MapSource::Ascii { path: path.to_path_buf(), markers: map.markers })
        }
        Kind::Ros => {
            let meta = ros::RosMapMeta::parse(&text).bad_input(|| shown.to_string())?;
            // map_server resolves a relative image against the YAML's folder, not the
            // working directory; `join` keeps an absolute image path as it is.
            let image = path.parent().unwrap_or(Path::new("")).join(&meta.image);
            let bytes = fs::read(&image).bad_input(|| {
                format!("{shown}: image `{}`: cannot read {}", meta.image, image.display())
            })?;
            let truth = ros::truth_from_image(&meta, &bytes).bad_input(|| shown.to_string())?;
            (truth, MapSource::Ros { yaml: path.to_path_buf(), image, meta })
        }
    };
    Ok(LoadedMap { name, truth, source })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::{is_bad_input, one_line};

    const TINY: &str = "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n";

    #[test]
    fn shipped_names_resolve_before_files() {
        let table = [ShippedMap { name: "tiny", movingai: TINY, description: "test" }];
        let m = load_with("tiny", &table).unwrap();
        assert_eq!((m.name.as_str(), m.truth.width(), m.truth.free_count()), ("tiny", 3, 5));
        assert!(matches!(m.source, MapSource::Shipped));
    }

    #[test]
    fn unknown_name_lists_the_shipped_maps() {
        let table = [ShippedMap { name: "tiny", movingai: TINY, description: "test" }];
        let err = load_with("huge", &table).unwrap_err();
        assert!(is_bad_input(&err));
        let msg = one_line(&err);
        assert!(msg.starts_with("unknown map `huge`: not a shipped map (shipped: tiny)"), "{msg}");
        let msg = one_line(&load_with("huge", &[]).unwrap_err());
        assert!(msg.contains("(shipped: none)"), "{msg}");
    }

    #[test]
    fn a_near_miss_suggests_the_shipped_name() {
        let table = [
            ShippedMap { name: "maze", movingai: TINY, description: "test" },
            ShippedMap { name: "urban", movingai: TINY, description: "test" },
        ];
        let msg = one_line(&load_with("maez", &table).unwrap_err());
        assert!(msg.starts_with("unknown map `maez`: did you mean `maze`? not a shipped"), "{msg}");
        let msg = one_line(&load_with("Urban", &table).unwrap_err());
        assert!(msg.contains("did you mean `urban`?"), "{msg}");
        let msg = one_line(&load_with("atlantis", &table).unwrap_err());
        assert!(!msg.contains("did you mean"), "{msg}");
    }

    #[test]
    fn a_shipped_name_with_an_extension_or_an_empty_name_is_explained() {
        let table = [ShippedMap { name: "maze", movingai: TINY, description: "test" }];
        let msg = one_line(&load_with("maze.map", &table).unwrap_err());
        assert!(msg.contains("the shipped map is `--map maze`, without an extension"), "{msg}");
        let msg = one_line(&load_with("", &table).unwrap_err());
        assert!(msg.contains("empty map name"), "{msg}");
    }

    #[test]
    fn corrupt_shipped_map_is_internal() {
        let table = [ShippedMap { name: "bad", movingai: "type hex\n", description: "x" }];
        let err = load_with("bad", &table).unwrap_err();
        assert!(!is_bad_input(&err), "{err:#}");
    }

    #[test]
    fn missing_file_and_unknown_extension_are_bad_input() {
        let err = load_with("no/such/dir/m.map", &[]).unwrap_err();
        assert!(is_bad_input(&err));
        assert!(one_line(&err).starts_with("no/such/dir/m.map: cannot read: "), "{err:#}");
        let err = load_with("dir/m.png", &[]).unwrap_err();
        assert!(one_line(&err).starts_with("dir/m.png: unknown map file type"), "{err:#}");
    }
}
