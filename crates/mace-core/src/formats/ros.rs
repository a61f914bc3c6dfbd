//! ROS map_server maps: a YAML file of metadata naming an image whose pixels are occupancy.
//! Parsing is two steps because the image is a second file: [`RosMapMeta::parse`] reads the
//! YAML, the caller reads the image it names (relative to the YAML's folder, as map_server
//! does), then [`truth_from_image`] builds the grid. No file I/O happens here.
//!
//! Pixel semantics follow map_server. The grey level `v` of a pixel is the mean of its colour
//! channels (alpha ignored); its occupancy is `p = (255 − v) / 255`, or `v / 255` with
//! `negate`. Then, by `mode`:
//! - `trinary` (default): `p > occupied_thresh` occupied, `p < free_thresh` free, else unknown;
//! - `scale`: as trinary, but the in-between pixels get a graded occupancy (unknown where the
//!   pixel is transparent);
//! - `raw`: the grey level itself is the published value (`negate` and thresholds unused):
//!   0 free, 1–100 occupancy percent, above 100 unknown.
//!
//! A ground truth has no room for doubt, so **a cell is free exactly where map_server would
//! publish 0 (free)**; unknown, graded and occupied pixels are all walls. Treating doubt as a
//! wall never lets a simulated robot drive or see through something that may be solid. Grids
//! are axis-aligned: the origin's yaw is kept as metadata and not applied.

use super::{FormatError, snippet};
use crate::grid::{Grid, GridGeometry, Truth, TruthGrid};
use serde_yaml::{Mapping, Value};

/// How map_server turns pixel values into occupancy (the YAML's optional `mode`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum RosMapMode {
    /// Free / occupied / unknown by the two thresholds (map_server's default).
    #[default]
    Trinary,
    /// Like trinary, with graded occupancy between the thresholds.
    Scale,
    /// The grey level is the occupancy value itself.
    Raw,
}

/// The metadata of a map_server YAML file, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapMeta {
    /// The image file as written in the YAML: absolute, or relative to the YAML's folder.
    pub image: String,
    /// Metres per pixel (`resolution`), positive and finite.
    pub resolution_m: f64,
    /// World position of the lower-left pixel's outer corner (`origin[0..2]`), metres.
    pub origin_m: [f64; 2],
    /// Rotation of the map about its origin (`origin[2]`), radians counter-clockwise; 0 when
    /// the YAML gives only `[x, y]`. Metadata only: grids are axis-aligned.
    pub origin_yaw_rad: f64,
    /// Whether white means occupied (`negate`).
    pub negate: bool,
    /// Occupancy above which a pixel is occupied (`occupied_thresh`), in [0, 1].
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free (`free_thresh`), in [0, `occupied_thresh`].
    pub free_thresh: f64,
    /// Pixel interpretation (`mode`).
    pub mode: RosMapMode,
}

impl RosMapMeta {
    /// Parses and validates a map_server YAML document. Keys the format does not define are
    /// ignored, as map_server ignores them (map files often carry extra notes).
    ///
    /// # Errors
    /// [`FormatError::Yaml`] (with line and column) for text that is not YAML,
    /// [`FormatError::NotAMapping`] for a document that is not a `key: value` mapping,
    /// [`FormatError::MissingField`] and [`FormatError::BadField`] naming the field for a
    /// missing or invalid value: wrong type, `resolution ≤ 0`, a threshold outside [0, 1],
    /// `free_thresh > occupied_thresh`, an unknown `mode`.
    pub fn parse(yaml: &str) -> Result<Self, FormatError> {
        let doc: Value = serde_yaml::from_str(yaml).map_err(yaml_error)?;
        let Value::Mapping(map) = doc else {
            return Err(FormatError::NotAMapping);
        };

        let image = match required(&map, "image")? {
            Value::String(s) if !s.trim().is_empty() => s.clone(),
            v => return Err(bad("image", format!("expected a file name, found {}", show(v)))),
        };
        let resolution_m = number(&map, "resolution")?;
        if !(resolution_m.is_finite() && resolution_m > 0.0) {
            return Err(bad("resolution", format!("must be positive, found {resolution_m}")));
        }
        let (origin_m, origin_yaw_rad) = origin(required(&map, "origin")?)?;
        let negate = match required(&map, "negate")? {
            Value::Bool(b) => *b,
            Value::Number(n) if n.as_u64() == Some(0) => false,
            Value::Number(n) if n.as_u64() == Some(1) => true,
            v => return Err(bad("negate", format!("expected 0 or 1, found {}", show(v)))),
        };
        let occupied_thresh = threshold(&map, "occupied_thresh")?;
        let free_thresh = threshold(&map, "free_thresh")?;
        if free_thresh > occupied_thresh {
            return Err(bad(
                "free_thresh",
                format!("{free_thresh} is above occupied_thresh {occupied_thresh}"),
            ));
        }
        let mode = match map.get("mode") {
            None | Some(Value::Null) => RosMapMode::Trinary,
            Some(Value::String(s)) if s == "trinary" => RosMapMode::Trinary,
            Some(Value::String(s)) if s == "scale" => RosMapMode::Scale,
            Some(Value::String(s)) if s == "raw" => RosMapMode::Raw,
            Some(v) => {
                return Err(bad(
                    "mode",
                    format!("expected `trinary`, `scale` or `raw`, found {}", show(v)),
                ));
            }
        };
        Ok(Self {
            image,
            resolution_m,
            origin_m,
            origin_yaw_rad,
            negate,
            occupied_thresh,
            free_thresh,
            mode,
        })
    }

    /// Whether a pixel of grey level `grey` (0 black … 255 white) is a free cell: whether
    /// map_server would publish it as 0 (see the module docs).
    pub fn is_free_pixel(&self, grey: u8) -> bool {
        match self.mode {
            RosMapMode::Raw => grey == 0,
            // In scale mode the pixels between the thresholds are graded or (transparent)
            // unknown; both are walls here, so scale and trinary agree on what is free.
            RosMapMode::Trinary | RosMapMode::Scale => {
                let v = f64::from(grey);
                let occupancy = if self.negate { v / 255.0 } else { (255.0 - v) / 255.0 };
                occupancy < self.free_thresh
            }
        }
    }
}

/// Builds the ground truth from the bytes of the image the YAML names (PGM `P5`/`P2` or
/// PNG, 8 or 16 bits, grey or colour; the format is recognised from the bytes). Image row 0
/// is the top row, grid row 0; the geometry takes `resolution` and `origin` from `meta`.
///
/// # Errors
/// [`FormatError::Image`] naming `meta.image` when the bytes are not a decodable image (or
/// exceed the decoder's 512 MiB allocation limit), [`FormatError::Grid`] for an impossible
/// size.
///
/// # Complexity
/// `O(pixels)` after decoding.
pub fn truth_from_image(meta: &RosMapMeta, image_bytes: &[u8]) -> Result<TruthGrid, FormatError> {
    let image_error = |message: String| FormatError::Image { image: snippet(&meta.image), message };
    let reader = image::ImageReader::new(std::io::Cursor::new(image_bytes))
        .with_guessed_format()
        .map_err(|e| image_error(e.to_string()))?;
    if reader.format().is_none() {
        return Err(image_error("not a PGM or PNG image".into()));
    }
    let decoded = reader.decode().map_err(|e| image_error(e.to_string()))?;
    let (width, height) = (decoded.width(), decoded.height());
    let geom = GridGeometry::new(width, height, meta.resolution_m, meta.origin_m)?;
    let truth_of = |grey: u8| if meta.is_free_pixel(grey) { Truth::Free } else { Truth::Occupied };
    // map_server averages the colour channels; a grey image has one channel already.
    let cells: Vec<Truth> = if decoded.color().has_color() {
        decoded
            .into_rgb8()
            .pixels()
            .map(|p| {
                let sum = u16::from(p[0]) + u16::from(p[1]) + u16::from(p[2]);
                truth_of((sum / 3) as u8)
            })
            .collect()
    } else {
        decoded.into_luma8().pixels().map(|p| truth_of(p[0])).collect()
    };
    Ok(Grid::from_cells(geom, cells)?)
}

/// Converts a serde_yaml error into one naming the line and column.
fn yaml_error(e: serde_yaml::Error) -> FormatError {
    let (line, column) = e.location().map_or((1, 1), |l| (l.line(), l.column()));
    // serde_yaml repeats the position inside its message; it is already in front.
    let message = e.to_string().replacen(&format!(" at line {line} column {column}"), "", 1);
    FormatError::Yaml { line, column, message }
}

fn bad(field: &'static str, problem: String) -> FormatError {
    FormatError::BadField { field, problem }
}

fn required<'a>(map: &'a Mapping, field: &'static str) -> Result<&'a Value, FormatError> {
    match map.get(field) {
        None | Some(Value::Null) => Err(FormatError::MissingField { field }),
        Some(v) => Ok(v),
    }
}

fn number(map: &Mapping, field: &'static str) -> Result<f64, FormatError> {
    match required(map, field)? {
        Value::Number(n) => n.as_f64().ok_or_else(|| bad(field, format!("{n} is not a number"))),
        v => Err(bad(field, format!("expected a number, found {}", show(v)))),
    }
}

fn threshold(map: &Mapping, field: &'static str) -> Result<f64, FormatError> {
    let t = number(map, field)?;
    if (0.0..=1.0).contains(&t) {
        Ok(t)
    } else {
        Err(bad(field, format!("must lie in [0, 1], found {t}")))
    }
}

/// `origin: [x, y, yaw]`, three finite numbers, as map_server requires (it refuses a
/// two-value origin, so a file with one would not load in ROS either).
fn origin(v: &Value) -> Result<([f64; 2], f64), FormatError> {
    let expected = || bad("origin", format!("expected [x, y, yaw] in metres, found {}", show(v)));
    let Value::Sequence(items) = v else { return Err(expected()) };
    let mut xs = Vec::with_capacity(3);
    for item in items {
        match item {
            Value::Number(n) => match n.as_f64() {
                Some(x) if x.is_finite() => xs.push(x),
                _ => return Err(bad("origin", format!("{n} is not a finite number"))),
            },
            _ => return Err(expected()),
        }
    }
    match xs[..] {
        [x, y, yaw] => Ok(([x, y], yaw)),
        [_, _] => Err(bad(
            "origin",
            format!(
                "expected [x, y, yaw] in metres, found {} (map_server needs the yaw too; add \
                 0.0 for an unrotated map)",
                show(v)
            ),
        )),
        _ => Err(expected()),
    }
}

/// A YAML value as it would appear in the file, shortened for an error message.
fn show(v: &Value) -> String {
    let text = serde_yaml::to_string(v).unwrap_or_default();
    let one_line = text.trim().replace('\n', " ");
    format!("`{}`", snippet(&one_line))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;
    use proptest::prelude::*;

    const YAML: &str = "image: map.pgm\nresolution: 0.05\norigin: [-10.0, -2.5, 0.3]\n\
                        negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    fn meta() -> RosMapMeta {
        RosMapMeta::parse(YAML).unwrap()
    }

    #[test]
    fn parses_the_fields() {
        let m = meta();
        assert_eq!(m.image, "map.pgm");
        assert_eq!(m.resolution_m, 0.05);
        assert_eq!(m.origin_m, [-10.0, -2.5]);
        assert_eq!(m.origin_yaw_rad, 0.3);
        assert!(!m.negate);
        assert_eq!((m.occupied_thresh, m.free_thresh), (0.65, 0.196));
        assert_eq!(m.mode, RosMapMode::Trinary);
        let m = RosMapMeta::parse(&format!("{YAML}mode: raw\nextra_note: hi\n")).unwrap();
        assert_eq!(m.mode, RosMapMode::Raw);
        let m = RosMapMeta::parse(&YAML.replace("negate: 0", "negate: true")).unwrap();
        assert!(m.negate);
        let m = RosMapMeta::parse(&YAML.replace("[-10.0, -2.5, 0.3]", "[1, 2, 0]")).unwrap();
        assert_eq!((m.origin_m, m.origin_yaw_rad), ([1.0, 2.0], 0.0));
    }

    /// Issue 14: map_server requires three origin values; a two-value origin is refused
    /// with the fix in the message.
    #[test]
    fn a_two_value_origin_is_refused() {
        let e = RosMapMeta::parse(&YAML.replace("[-10.0, -2.5, 0.3]", "[0.0, 0.0]")).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("field `origin`: expected [x, y, yaw]"), "{text}");
        assert!(text.contains("add 0.0 for an unrotated map"), "{text}");
        let e = RosMapMeta::parse(&YAML.replace("[-10.0, -2.5, 0.3]", "[1, 2, 3, 4]")).unwrap_err();
        assert!(e.to_string().contains("field `origin`"), "{e}");
    }

    #[test]
    fn errors_name_the_field_or_line() {
        let cases = [
            (YAML.replace("resolution: 0.05\n", ""), "field `resolution`: missing"),
            (YAML.replace("0.05", "fine"), "field `resolution`: expected a number, found `fine`"),
            (YAML.replace("0.05", "0"), "field `resolution`: must be positive"),
            (YAML.replace("0.05", "-1"), "field `resolution`: must be positive, found -1"),
            (YAML.replace("0.65", "1.5"), "field `occupied_thresh`: must lie in [0, 1]"),
            (YAML.replace("0.196", "0.7"), "field `free_thresh`: 0.7 is above occupied_thresh"),
            (YAML.replace("negate: 0", "negate: 2"), "field `negate`: expected 0 or 1"),
            (YAML.replace("[-10.0, -2.5, 0.3]", "[1]"), "field `origin`: expected [x, y, yaw]"),
            (YAML.replace("[-10.0, -2.5, 0.3]", "here"), "field `origin`"),
            (YAML.replace("image: map.pgm", "image: [a]"), "field `image`: expected a file"),
            (YAML.replace("image: map.pgm", "image:"), "field `image`: missing"),
            (format!("{YAML}mode: fancy\n"), "field `mode`: expected `trinary`"),
            ("origin: [1, 2\nimage: x\n".to_string(), "line 2, column 6: bad YAML"),
            ("image: a\nimage: b\n".to_string(), "duplicate entry"),
            (String::new(), "line 1: expected a YAML mapping"),
            ("- 1\n".to_string(), "line 1: expected a YAML mapping"),
        ];
        for (text, want) in cases {
            let err = RosMapMeta::parse(&text).unwrap_err().to_string();
            assert!(err.contains(want), "{text:?}: got {err:?}, want {want:?}");
        }
    }

    #[test]
    fn trinary_thresholds_and_unknown_is_occupied() {
        let m = meta();
        // p = (255 - v) / 255: white free, black occupied, 205 (p ≈ 0.196) unknown → wall.
        assert!(m.is_free_pixel(255));
        assert!(m.is_free_pixel(254));
        assert!(!m.is_free_pixel(205), "unknown grey is a wall in a ground truth");
        assert!(!m.is_free_pixel(0));
        let neg = RosMapMeta { negate: true, ..m.clone() };
        assert!(neg.is_free_pixel(0));
        assert!(!neg.is_free_pixel(255));
        let scale = RosMapMeta { mode: RosMapMode::Scale, ..m.clone() };
        assert!(scale.is_free_pixel(255) && !scale.is_free_pixel(150));
        let raw = RosMapMeta { mode: RosMapMode::Raw, ..m };
        assert!(raw.is_free_pixel(0));
        assert!(!raw.is_free_pixel(50) && !raw.is_free_pixel(100) && !raw.is_free_pixel(255));
    }

    #[test]
    fn ascii_pgm_keeps_rows_and_geometry() {
        // Row 0 (top): free, occupied, unknown; row 1: occupied, free, free.
        let pgm = "P2\n3 2\n255\n255 0 205\n0 254 255\n";
        let g = truth_from_image(&meta(), pgm.as_bytes()).unwrap();
        assert_eq!((g.width(), g.height()), (3, 2));
        let free: Vec<bool> = g.cells().iter().map(|&c| c == Truth::Free).collect();
        assert_eq!(free, [true, false, false, false, true, true]);
        assert_eq!(g.geometry().resolution_m(), 0.05);
        assert_eq!(g.geometry().origin_m(), [-10.0, -2.5]);
        // The bottom-left cell's centre is half a pixel inside the origin corner.
        let c = g.geometry().cell_center_m(Cell::new(0, 1));
        assert!((c[0] + 9.975).abs() < 1e-12 && (c[1] + 2.475).abs() < 1e-12);
    }

    #[test]
    fn binary_pgm_and_colour_png_agree() {
        let greys = [255u8, 0, 205, 0, 254, 255];
        let mut pgm = b"P5\n3 2\n255\n".to_vec();
        pgm.extend_from_slice(&greys);
        let from_pgm = truth_from_image(&meta(), &pgm).unwrap();
        let rgb = image::RgbImage::from_fn(3, 2, |x, y| {
            let v = greys[(y * 3 + x) as usize];
            image::Rgb([v, v, v])
        });
        let mut png = Vec::new();
        rgb.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
        assert_eq!(truth_from_image(&meta(), &png).unwrap(), from_pgm);
    }

    #[test]
    fn undecodable_image_is_a_clear_error() {
        let err = truth_from_image(&meta(), b"hello").unwrap_err().to_string();
        assert!(err.contains("image `map.pgm`") && err.contains("not a PGM or PNG"), "{err}");
        let err = truth_from_image(&meta(), b"P5\n3 2\n255\n\x00").unwrap_err().to_string();
        assert!(err.starts_with("image `map.pgm`: cannot decode"), "{err}");
    }

    proptest! {
        #[test]
        fn parse_never_panics(text in "\\PC*") {
            let _ = RosMapMeta::parse(&text);
        }

        #[test]
        fn parse_never_panics_on_near_misses(
            key in "(image|resolution|origin|negate|occupied_thresh|free_thresh|mode)",
            value in "[\\[\\]0-9a-z.,: -]{0,12}",
        ) {
            let text = YAML.lines()
                .map(|l| if l.starts_with(&*key) { format!("{key}: {value}") } else { l.to_string() })
                .collect::<Vec<_>>()
                .join("\n");
            let _ = RosMapMeta::parse(&text);
        }

        #[test]
        fn image_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..64)) {
            let _ = truth_from_image(&meta(), &bytes);
        }

        #[test]
        fn pgm_like_bytes_never_panic(
            header in "P[25]\n[0-9]{1,3} [0-9]{1,3}\n[0-9]{1,5}\n",
            body in proptest::collection::vec(any::<u8>(), 0..64),
        ) {
            let mut bytes = header.into_bytes();
            bytes.extend(body);
            let _ = truth_from_image(&meta(), &bytes);
        }
    }
}
