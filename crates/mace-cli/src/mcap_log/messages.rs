//! The messages of a trial log as serde structs shaped like Foxglove's schemas, and the
//! builders that turn mace's plain inputs (grids, a [`SceneFrame`] of world positions) into
//! them. Everything is in the `map` frame: `x` east, `y` north, metres, as in
//! [`mace_core::GridGeometry`].
//!
//! Grids are re-ordered for Foxglove, whose `foxglove.Grid` puts cell (0, 0) at the pose
//! origin with rows going `+y`, while mace's row 0 is the top (north) row: row `r` of the
//! message is mace row `height - 1 - r`, and the pose origin is the grid's lower-left
//! corner, so the picture is the right way up. This module does no I/O.

use base64::Engine as _;
use mace_core::{Belief, BeliefGrid, Grid as CoreGrid, Truth, TruthGrid};
use serde::Serialize;

/// The fixed frame every message is drawn in.
pub const MAP_FRAME: &str = "map";

/// Byte of a free cell in `/map/truth`.
pub const TRUTH_FREE: u8 = 0;
/// Byte of an occupied cell in `/map/truth`.
pub const TRUTH_OCCUPIED: u8 = 100;
/// Byte of a cell believed free in `/robot_<k>/belief`.
pub const BELIEF_FREE: u8 = 0;
/// Byte of an unknown cell in `/robot_<k>/belief`: the 50 % occupancy prior, so a
/// white-to-black gradient over 0..100 shows it mid-grey between free and occupied.
pub const BELIEF_UNKNOWN: u8 = 50;
/// Byte of a cell believed occupied in `/robot_<k>/belief`.
pub const BELIEF_OCCUPIED: u8 = 100;

/// Height of belief grids in the map frame, metres.
pub const BELIEF_Z_M: f64 = 0.0;
/// Height of the truth grid, just above the beliefs so that a translucent truth overlay
/// (walls only, see `docs/foxglove.md`) draws on top of them.
pub const TRUTH_Z_M: f64 = 0.02;

/// Name of the single field of every grid message.
pub const GRID_FIELD: &str = "value";
/// `foxglove.NumericType.UINT8`.
const NUMERIC_UINT8: u8 = 1;

/// Appends the JSON of `value` to `out`, with [`ShortFloats`] for its numbers.
///
/// # Errors
/// When `value` cannot be serialised (never, for the message types here).
pub fn write_json<T: Serialize + ?Sized>(out: &mut Vec<u8>, value: &T) -> serde_json::Result<()> {
    let mut serializer = serde_json::Serializer::with_formatter(out, ShortFloats);
    value.serialize(&mut serializer)
}

/// serde_json's compact output, except that a float that is exactly a whole number of
/// thousandths (below 1e9 in size) is written by a short integer path instead of the
/// general shortest-representation algorithm. Scenes are made of such numbers (cell centres
/// like `123.5` on metre grids, sizes, heights, colour channels, `0` and `1` of quaternions),
/// and formatting floats was the largest cost of writing them. The text parses back to the
/// same `f64`: both it and the `f64` are the value `n / 1000` correctly rounded. Other
/// floats take serde_json's own path.
#[derive(Clone, Copy, Debug, Default)]
pub struct ShortFloats;

impl serde_json::ser::Formatter for ShortFloats {
    fn write_f64<W: ?Sized + std::io::Write>(
        &mut self,
        writer: &mut W,
        value: f64,
    ) -> std::io::Result<()> {
        let mut text = [0u8; 24];
        match thousandths(value, &mut text) {
            Some(len) => writer.write_all(&text[..len]),
            None => serde_json::ser::CompactFormatter.write_f64(writer, value),
        }
    }
}

/// Writes `value` as `[-]int.frac` into `text` when it is exactly `n / 1000` (in `f64`) with
/// `|value| < 1e9`, dropping trailing zeros of the fraction but keeping one digit; returns
/// the length, or `None` for any other value (NaN and infinities included).
fn thousandths(value: f64, text: &mut [u8; 24]) -> Option<usize> {
    // Also turns away NaN and the infinities.
    if !value.is_finite() || value.abs() >= 1e9 {
        return None;
    }
    // Rounded by adding a half and truncating (`f64::round` is a library call on baseline
    // x86-64); an off-by-one at a tie is harmless, since the check below rejects any `n`
    // that is not exactly the value.
    let n = (value.abs() * 1000.0 + 0.5) as u64;
    if n as f64 / 1000.0 != value.abs() {
        return None;
    }
    let (whole, mut frac) = (n / 1000, n % 1000);
    let mut digits = 3;
    while digits > 1 && frac % 10 == 0 {
        frac /= 10;
        digits -= 1;
    }
    // Written backwards from the end of the buffer: fraction, point, whole part, sign.
    let mut at = text.len();
    for _ in 0..digits {
        at -= 1;
        text[at] = b'0' + (frac % 10) as u8;
        frac /= 10;
    }
    at -= 1;
    text[at] = b'.';
    let mut rest = whole;
    loop {
        at -= 1;
        text[at] = b'0' + (rest % 10) as u8;
        rest /= 10;
        if rest == 0 {
            break;
        }
    }
    if value.is_sign_negative() {
        at -= 1;
        text[at] = b'-';
    }
    let len = text.len() - at;
    text.copy_within(at.., 0);
    Some(len)
}

/// A timestamp: whole seconds and nanoseconds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds, `< 1e9`.
    pub nsec: u32,
}

impl Time {
    /// The time `ns` nanoseconds after the epoch.
    pub fn from_ns(ns: u64) -> Self {
        Self { sec: ns / 1_000_000_000, nsec: (ns % 1_000_000_000) as u32 }
    }
}

/// A relative time span (`foxglove` `duration`); zero means "for ever" for entity lifetimes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i64,
    /// Nanoseconds, `< 1e9`.
    pub nsec: u32,
}

/// A 3D vector or point, metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Vector3 {
    /// East.
    pub x: f64,
    /// North.
    pub y: f64,
    /// Up.
    pub z: f64,
}

impl Vector3 {
    /// The point `p_m` of the map plane lifted to height `z_m`.
    pub fn at(p_m: [f64; 2], z_m: f64) -> Self {
        Self { x: p_m[0], y: p_m[1], z: z_m }
    }

    /// The same length `d` along every axis.
    pub fn splat(d: f64) -> Self {
        Self { x: d, y: d, z: d }
    }
}

/// A 2D vector.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Vector2 {
    /// Along x.
    pub x: f64,
    /// Along y.
    pub y: f64,
}

/// A rotation quaternion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (real part).
    pub w: f64,
}

impl Quaternion {
    /// No rotation.
    pub const IDENTITY: Self = Self { x: 0.0, y: 0.0, z: 0.0, w: 1.0 };
}

/// A position and orientation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pose {
    /// Position, metres.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

impl Pose {
    /// At `position`, unrotated.
    pub fn at(position: Vector3) -> Self {
        Self { position, orientation: Quaternion::IDENTITY }
    }
}

/// An RGBA colour, each channel in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha (opacity).
    pub a: f64,
}

impl Color {
    /// The same colour with opacity `a`.
    pub fn alpha(self, a: f64) -> Self {
        Self { a, ..self }
    }

    /// The colour moved the fraction `t` of the way to white.
    pub fn lighten(self, t: f64) -> Self {
        let mix = |c: f64| c + (1.0 - c) * t;
        Self { r: mix(self.r), g: mix(self.g), b: mix(self.b), a: self.a }
    }
}

/// Robot colours, cycled by robot id: ten well-separated hues (the Tableau-10 family,
/// rounded), which stay readable on both the light grid cells and Foxglove's dark background.
const PALETTE: [(f64, f64, f64); 10] = [
    (0.12, 0.47, 0.71),
    (1.0, 0.5, 0.05),
    (0.17, 0.63, 0.17),
    (0.84, 0.15, 0.16),
    (0.58, 0.4, 0.74),
    (0.55, 0.34, 0.29),
    (0.89, 0.47, 0.76),
    (0.5, 0.5, 0.5),
    (0.74, 0.74, 0.13),
    (0.09, 0.75, 0.81),
];

/// The colour of robot `id`.
pub fn robot_color(id: usize) -> Color {
    let (r, g, b) = PALETTE[id % PALETTE.len()];
    Color { r, g, b, a: 1.0 }
}

/// Corridors of communication windows: gold, shared by both robots of the pair.
const CORRIDOR_COLOR: Color = Color { r: 1.0, g: 0.8, b: 0.1, a: 0.9 };
/// Live communication links.
const LINK_COLOR: Color = Color { r: 0.2, g: 0.95, b: 0.35, a: 0.9 };

/// One field of a packed grid cell.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PackedElementField {
    /// Field name.
    pub name: &'static str,
    /// Byte offset inside a cell.
    pub offset: u32,
    /// `foxglove.NumericType`.
    #[serde(rename = "type")]
    pub numeric_type: u8,
}

/// `foxglove.Grid` without its `data` field, which [`GridEncoder`] appends as raw text
/// (base64 needs no JSON escaping, and scanning 400 kB of it for escapes is most of what
/// serialising it as a string would cost).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridHeader {
    /// Time of the grid.
    pub timestamp: Time,
    /// Frame the pose is given in.
    pub frame_id: &'static str,
    /// Corner of cell (0, 0) (the grid's lower-left corner) and orientation.
    pub pose: Pose,
    /// Cells per row.
    pub column_count: u32,
    /// Cell size, metres.
    pub cell_size: Vector2,
    /// Bytes between rows.
    pub row_stride: u32,
    /// Bytes between cells of a row.
    pub cell_stride: u32,
    /// The single [`GRID_FIELD`] field, a UINT8 at offset 0.
    pub fields: [PackedElementField; 1],
}

/// Cells per block of the incremental base64 update: a multiple of 3, so that each block
/// encodes to its own 4/3 as many characters with no padding, and large enough that
/// comparing a block costs a few vector instructions.
const BASE64_BLOCK_CELLS: usize = 192;

/// The text between a grid message's header fields and its base64 data.
const DATA_OPEN: &[u8] = b",\"data\":\"";
/// The text after the base64 data.
const DATA_CLOSE: &[u8] = b"\"}";

/// Encodes the grid messages of one topic into a message buffer it keeps, with the previous
/// message's cells: a belief changes in a few places between two messages, so only the
/// blocks of cells that differ are base64-encoded again, in place. The buffer holds room for
/// the header, then the data field; the header of each message is written right-aligned
/// into that room, so a message is one slice of the buffer and is never copied whole.
/// Nothing is allocated once the buffers have grown to the grid's size. Use one encoder per
/// topic (the saving comes from consecutive grids of the same robot).
#[derive(Debug, Default)]
pub struct GridEncoder {
    /// The cells of the grid being encoded, in Foxglove order.
    fresh: Vec<u8>,
    /// The cells of the previous grid, whose base64 text `message` holds.
    cells: Vec<u8>,
    /// Header room, [`DATA_OPEN`], the base64 text, [`DATA_CLOSE`].
    message: Vec<u8>,
    /// Bytes of header room at the start of `message`.
    room: usize,
    /// The header of the message being encoded, without its closing brace.
    header: Vec<u8>,
}

impl GridEncoder {
    /// The JSON of a `/map/truth` message for `truth` at `time`.
    ///
    /// # Errors
    /// When the header cannot be serialised (never, for these plain fields).
    ///
    /// # Complexity
    /// `O(cells)`: one pass to map and re-order the cells and one to compare them with the
    /// previous grid's, then base64 for the blocks that differ.
    pub fn truth_json(&mut self, truth: &TruthGrid, time: Time) -> anyhow::Result<&[u8]> {
        self.grid_json(truth, truth_byte, time, TRUTH_Z_M)
    }

    /// The JSON of a `/robot_<k>/belief` message for `belief` at `time`.
    ///
    /// # Errors
    /// As [`Self::truth_json`].
    ///
    /// # Complexity
    /// `O(cells)`, as [`Self::truth_json`].
    pub fn belief_json(&mut self, belief: &BeliefGrid, time: Time) -> anyhow::Result<&[u8]> {
        self.grid_json(belief, belief_byte, time, BELIEF_Z_M)
    }

    fn grid_json<T: Copy>(
        &mut self,
        grid: &CoreGrid<T>,
        byte: impl Fn(T) -> u8,
        time: Time,
        z_m: f64,
    ) -> anyhow::Result<&[u8]> {
        flip_rows_into(grid, byte, &mut self.fresh);
        let geom = grid.geometry();
        let resolution_m = geom.resolution_m();
        let header = GridHeader {
            timestamp: time,
            frame_id: MAP_FRAME,
            pose: Pose::at(Vector3::at(geom.origin_m(), z_m)),
            column_count: geom.width(),
            cell_size: Vector2 { x: resolution_m, y: resolution_m },
            row_stride: geom.width(),
            cell_stride: 1,
            fields: [PackedElementField {
                name: GRID_FIELD,
                offset: 0,
                numeric_type: NUMERIC_UINT8,
            }],
        };
        self.header.clear();
        write_json(&mut self.header, &header)?;
        // serde_json closes a struct with `}` and nothing after it: drop it, so the data
        // field follows the header fields. The standard base64 alphabet (letters, digits,
        // `+`, `/`, `=`) needs no escaping in a JSON string.
        anyhow::ensure!(
            self.header.pop() == Some(b'}'),
            "the grid header did not serialise as a JSON object"
        );
        let text_len = base64::encoded_len(self.fresh.len(), true)
            .ok_or_else(|| anyhow::anyhow!("{} cells are too many to encode", self.fresh.len()))?;
        let engine = &base64::engine::general_purpose::STANDARD;
        let data_at = self.room + DATA_OPEN.len();
        let laid_out = self.cells.len() == self.fresh.len()
            && self.header.len() <= self.room
            && self.message.len() == data_at + text_len + DATA_CLOSE.len();
        if laid_out {
            let text_block = BASE64_BLOCK_CELLS / 3 * 4;
            let text = &mut self.message[data_at..data_at + text_len];
            let blocks =
                self.fresh.chunks(BASE64_BLOCK_CELLS).zip(self.cells.chunks(BASE64_BLOCK_CELLS));
            for (k, (new, old)) in blocks.enumerate() {
                if new != old {
                    // Every block but the last is whole, so block k's text starts at
                    // k × text_block; the last one ends with the padding.
                    engine.encode_slice(new, text.get_mut(k * text_block..).unwrap_or_default())?;
                }
            }
        } else {
            // First message, or a new size: lay the buffer out again, with room for twice
            // this header (timestamps grow by a few digits over a trial).
            self.room = 2 * self.header.len();
            self.message.clear();
            self.message.resize(self.room, b' ');
            self.message.extend_from_slice(DATA_OPEN);
            let data_at = self.message.len();
            self.message.resize(data_at + text_len, 0);
            engine.encode_slice(&self.fresh, &mut self.message[data_at..])?;
            self.message.extend_from_slice(DATA_CLOSE);
        }
        std::mem::swap(&mut self.fresh, &mut self.cells);
        let start = self.room - self.header.len();
        self.message[start..self.room].copy_from_slice(&self.header);
        Ok(&self.message[start..])
    }
}

fn truth_byte(t: Truth) -> u8 {
    match t {
        Truth::Free => TRUTH_FREE,
        Truth::Occupied => TRUTH_OCCUPIED,
    }
}

fn belief_byte(b: Belief) -> u8 {
    // A sum of selects rather than a `match`, which compiles to a table lookup by shifting
    // that does not vectorise; this runs for every cell of every belief message.
    u8::from(b == Belief::Unknown) * BELIEF_UNKNOWN
        + u8::from(b == Belief::Free) * BELIEF_FREE
        + u8::from(b == Belief::Occupied) * BELIEF_OCCUPIED
}

/// Writes `grid`'s cells through `byte` into `out` in Foxglove order: mace row
/// `height - 1` (the south edge) first. `out` is resized to the grid and reused.
fn flip_rows_into<T: Copy>(grid: &CoreGrid<T>, byte: impl Fn(T) -> u8, out: &mut Vec<u8>) {
    // Sized (without clearing: every byte is overwritten) and filled row by row through
    // slices, which the compiler turns into a branch-free loop; pushing cell by cell costs a
    // capacity check each.
    out.resize(grid.len(), 0);
    let width = grid.width() as usize;
    let rows = grid.cells().chunks_exact(width).rev();
    for (dst, row) in out.chunks_exact_mut(width).zip(rows) {
        for (d, &c) in dst.iter_mut().zip(row) {
            *d = byte(c);
        }
    }
}

/// What one robot plans and knows of the unexplored space, as `/robot_<k>/plan` (path and
/// target) and `/robot_<k>/frontiers` (frontiers and regions) draw it. Positions are world metres in the map frame
/// (cell centres from [`mace_core::GridGeometry::cell_center_m`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanDraw {
    /// Planned path, in travel order (drawn when it has two points or more).
    pub path_m: Vec<[f64; 2]>,
    /// Current target, if any.
    pub target_m: Option<[f64; 2]>,
    /// Frontier representatives this robot knows.
    pub frontiers_m: Vec<[f64; 2]>,
    /// Region points this robot knows.
    pub regions_m: Vec<[f64; 2]>,
}

/// One robot as drawn at one step: its pose and state on `/scene`, its plan on
/// `/robot_<k>/plan` and `/robot_<k>/frontiers`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotDraw {
    /// Robot id (colour and entity ids follow it).
    pub id: usize,
    /// Current position, world metres.
    pub pos_m: [f64; 2],
    /// Whether the robot is waiting at a communication point.
    pub waiting: bool,
    /// What it plans.
    pub plan: PlanDraw,
}

/// A communication corridor `C_ab` between robots `a` and `b`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CorridorDraw {
    /// One robot of the pair.
    pub a: usize,
    /// The other robot of the pair.
    pub b: usize,
    /// The corridor's cells, as world positions, from one end to the other.
    pub points_m: Vec<[f64; 2]>,
}

/// Everything `/scene`, `/tf`, the plan and frontier topics and `/corridors` show at one
/// step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneFrame {
    /// Every robot.
    pub robots: Vec<RobotDraw>,
    /// Scheduled corridors.
    pub corridors: Vec<CorridorDraw>,
    /// Live links as pairs of robot ids.
    pub links: Vec<(usize, usize)>,
}

/// Marker sizes, all proportional to the map's cell size so a scene looks the same on a
/// 5 cm office map and a 1 m maze. Lines and labels are scale-invariant (pixels).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneStyle {
    /// Edge of one map cell, metres.
    pub cell_m: f64,
}

impl SceneStyle {
    fn robot_diameter_m(&self) -> f64 {
        3.0 * self.cell_m
    }
}

/// `foxglove.SceneEntityDeletion`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneEntityDeletion {
    /// Entities older than this are deleted.
    pub timestamp: Time,
    /// 0 = matching id, 1 = all.
    #[serde(rename = "type")]
    pub kind: u8,
    /// Id for a matching-id deletion.
    pub id: String,
}

/// `foxglove.KeyValuePair`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `foxglove.CubePrimitive` and `foxglove.SpherePrimitive` (the same fields).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SizedPrimitive {
    /// Centre.
    pub pose: Pose,
    /// Extent along each axis, metres.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CylinderPrimitive {
    /// Centre.
    pub pose: Pose,
    /// Bounding box, metres.
    pub size: Vector3,
    /// Bottom radius as a fraction of the box.
    pub bottom_scale: f64,
    /// Top radius as a fraction of the box.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.LinePrimitive`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinePrimitive {
    /// 0 = strip, 1 = loop, 2 = list of segments.
    #[serde(rename = "type")]
    pub kind: u8,
    /// Origin of the points.
    pub pose: Pose,
    /// Width (pixels when `scale_invariant`).
    pub thickness: f64,
    /// Whether `thickness` is in pixels.
    pub scale_invariant: bool,
    /// Vertices.
    pub points: Vec<Vector3>,
    /// Colour of the whole line.
    pub color: Color,
    /// Per-vertex colours (unused: empty).
    pub colors: [Color; 0],
    /// Vertex indices (unused: empty means "all, in order").
    pub indices: [u32; 0],
}

/// `foxglove.TextPrimitive`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TextPrimitive {
    /// Anchor.
    pub pose: Pose,
    /// Whether the text always faces the camera.
    pub billboard: bool,
    /// Size (pixels when `scale_invariant`).
    pub font_size: f64,
    /// Whether `font_size` is in pixels.
    pub scale_invariant: bool,
    /// Colour.
    pub color: Color,
    /// The text.
    pub text: String,
}

/// `foxglove.SceneEntity`. Arrows, triangle lists and models are never used and always
/// serialise as empty arrays (the schema requires every list).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneEntity {
    /// Time of the entity.
    pub timestamp: Time,
    /// Frame of the primitives.
    pub frame_id: &'static str,
    /// Stable id: an entity replaces the previous one with the same id.
    pub id: String,
    /// Zero: shown until replaced or deleted.
    pub lifetime: Duration,
    /// Whether the entity follows its frame (it is in the fixed frame, so no).
    pub frame_locked: bool,
    /// Extra key/value facts shown when the entity is selected.
    pub metadata: Vec<KeyValuePair>,
    /// Unused.
    pub arrows: [u8; 0],
    /// Cubes.
    pub cubes: Vec<SizedPrimitive>,
    /// Spheres.
    pub spheres: Vec<SizedPrimitive>,
    /// Cylinders.
    pub cylinders: Vec<CylinderPrimitive>,
    /// Lines.
    pub lines: Vec<LinePrimitive>,
    /// Unused.
    pub triangles: [u8; 0],
    /// Texts.
    pub texts: Vec<TextPrimitive>,
    /// Unused.
    pub models: [u8; 0],
}

impl SceneEntity {
    fn new(id: String, time: Time) -> Self {
        Self {
            timestamp: time,
            frame_id: MAP_FRAME,
            id,
            lifetime: Duration { sec: 0, nsec: 0 },
            frame_locked: false,
            metadata: Vec::new(),
            arrows: [],
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: [],
            texts: Vec::new(),
            models: [],
        }
    }
}

/// `foxglove.SceneUpdate`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneUpdate {
    /// Applied before `entities`.
    pub deletions: Vec<SceneEntityDeletion>,
    /// Entities to add or replace.
    pub entities: Vec<SceneEntity>,
}

/// `foxglove.SceneEntityDeletionType.ALL`.
const DELETE_ALL: u8 = 1;
/// `foxglove.LineType` values.
const LINE_STRIP: u8 = 0;
const LINE_LIST: u8 = 2;

/// Heights of the scene layers above the grids, in cells.
const PATH_Z_CELLS: f64 = 0.3;
const LINK_Z_CELLS: f64 = 0.6;
const MARKER_Z_CELLS: f64 = 0.5;

/// Checks that every link and corridor of `frame` names robots that are in it.
///
/// # Errors
/// The first link or corridor that names a robot id missing from `frame.robots`.
pub fn check_frame(frame: &SceneFrame) -> anyhow::Result<()> {
    let known = |id: usize| frame.robots.iter().any(|r| r.id == id);
    for corridor in &frame.corridors {
        for id in [corridor.a, corridor.b] {
            if !known(id) {
                anyhow::bail!(
                    "corridor {}-{} names robot {id}, which is not in the frame",
                    corridor.a,
                    corridor.b
                );
            }
        }
    }
    for &(a, b) in &frame.links {
        for id in [a, b] {
            if !known(id) {
                anyhow::bail!("link {a}-{b} names robot {id}, which is not in the frame");
            }
        }
    }
    Ok(())
}

/// Builds the `/scene` update for `frame` at `time`: what moves every step.
///
/// The update first deletes every entity of the topic, then adds each robot (`robot_<k>`)
/// and the live links (`links`) under stable ids, so Foxglove replaces rather than
/// accumulates, and a link that is gone this step vanishes with it.
///
/// # Errors
/// When a link or corridor names a robot id that is not in `frame.robots`.
///
/// # Complexity
/// `O(robots · (robots + links))`; robot look-ups are linear scans of a small team.
pub fn scene_update(
    frame: &SceneFrame,
    time: Time,
    style: &SceneStyle,
) -> anyhow::Result<SceneUpdate> {
    check_frame(frame)?;
    let mut entities = Vec::with_capacity(frame.robots.len() + 1);
    for robot in &frame.robots {
        entities.push(robot_body(robot, time, style));
    }
    if !frame.links.is_empty() {
        let mut points = Vec::with_capacity(2 * frame.links.len());
        for &(a, b) in &frame.links {
            for id in [a, b] {
                if let Some(robot) = frame.robots.iter().find(|r| r.id == id) {
                    points.push(robot.pos_m);
                }
            }
        }
        let mut e = SceneEntity::new("links".to_owned(), time);
        e.lines.push(line(LINE_LIST, &points, LINK_Z_CELLS * style.cell_m, 3.0, LINK_COLOR));
        entities.push(e);
    }
    Ok(SceneUpdate { deletions: delete_all(time), entities })
}

/// Builds robot `robot.id`'s `/robot_<k>/plan` update at `time`: its path
/// (`robot_<k>/path`) and target (`robot_<k>/target`), which change when it replans.
///
/// Like `/scene`, the update deletes every entity of its topic first and then adds the
/// topic's whole current content (each entity only when there is something to draw), so
/// the latest message alone is the state: a viewer that seeks shows the right plan without
/// replaying earlier messages.
///
/// # Complexity
/// `O(path points)`.
pub fn plan_update(robot: &RobotDraw, time: Time, style: &SceneStyle) -> SceneUpdate {
    let cell = style.cell_m;
    let color = robot_color(robot.id);
    let plan = &robot.plan;
    let mut entities = Vec::with_capacity(2);
    if plan.path_m.len() >= 2 {
        let mut e = SceneEntity::new(format!("robot_{}/path", robot.id), time);
        e.lines.push(line(LINE_STRIP, &plan.path_m, PATH_Z_CELLS * cell, 2.0, color));
        entities.push(e);
    }
    if let Some(target) = plan.target_m {
        let mut e = SceneEntity::new(format!("robot_{}/target", robot.id), time);
        e.cylinders.push(CylinderPrimitive {
            pose: Pose::at(Vector3::at(target, 0.15 * cell)),
            size: Vector3 { x: 2.5 * cell, y: 2.5 * cell, z: 0.3 * cell },
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: color.alpha(0.7),
        });
        entities.push(e);
    }
    SceneUpdate { deletions: delete_all(time), entities }
}

/// Builds robot `robot.id`'s `/robot_<k>/frontiers` update at `time`: the frontier
/// representatives (`robot_<k>/frontiers`) and region points (`robot_<k>/regions`) it
/// knows, which change less often than its path; the whole content after deleting the
/// topic's entities, as [`plan_update`].
///
/// # Complexity
/// `O(frontiers + regions)`.
pub fn frontiers_update(robot: &RobotDraw, time: Time, style: &SceneStyle) -> SceneUpdate {
    let cell = style.cell_m;
    let color = robot_color(robot.id);
    let plan = &robot.plan;
    let mut entities = Vec::with_capacity(2);
    if !plan.frontiers_m.is_empty() {
        let mut e = SceneEntity::new(format!("robot_{}/frontiers", robot.id), time);
        let c = color.lighten(0.35).alpha(0.9);
        e.spheres.extend(plan.frontiers_m.iter().map(|&p| SizedPrimitive {
            pose: Pose::at(Vector3::at(p, MARKER_Z_CELLS * cell)),
            size: Vector3::splat(1.2 * cell),
            color: c,
        }));
        entities.push(e);
    }
    if !plan.regions_m.is_empty() {
        let mut e = SceneEntity::new(format!("robot_{}/regions", robot.id), time);
        let c = color.alpha(0.45);
        e.cubes.extend(plan.regions_m.iter().map(|&p| SizedPrimitive {
            pose: Pose::at(Vector3::at(p, MARKER_Z_CELLS * cell)),
            size: Vector3 { x: 2.5 * cell, y: 2.5 * cell, z: 0.5 * cell },
            color: c,
        }));
        entities.push(e);
    }
    SceneUpdate { deletions: delete_all(time), entities }
}

/// Builds the `/corridors` update at `time`: every corridor (`corridor_<a>_<b>`), after
/// deleting every entity of the topic, as [`plan_update`] does. The caller checks that the
/// corridors name robots of the frame ([`check_frame`]).
///
/// # Complexity
/// `O(corridor cells)`.
pub fn corridors_update(corridors: &[CorridorDraw], time: Time, style: &SceneStyle) -> SceneUpdate {
    let cell = style.cell_m;
    let mut entities = Vec::with_capacity(corridors.len());
    for corridor in corridors {
        let (Some(&first), Some(&last)) = (corridor.points_m.first(), corridor.points_m.last())
        else {
            continue;
        };
        let mut e = SceneEntity::new(format!("corridor_{}_{}", corridor.a, corridor.b), time);
        e.lines.push(line(LINE_STRIP, &[first, last], PATH_Z_CELLS * cell, 4.0, CORRIDOR_COLOR));
        e.spheres.extend(corridor.points_m.iter().map(|&p| SizedPrimitive {
            pose: Pose::at(Vector3::at(p, PATH_Z_CELLS * cell)),
            size: Vector3::splat(0.8 * cell),
            color: CORRIDOR_COLOR,
        }));
        let mid = [(first[0] + last[0]) / 2.0, (first[1] + last[1]) / 2.0];
        e.texts.push(label(
            mid,
            2.0 * cell,
            format!("C{}-{}", corridor.a, corridor.b),
            CORRIDOR_COLOR.alpha(1.0),
        ));
        entities.push(e);
    }
    SceneUpdate { deletions: delete_all(time), entities }
}

fn delete_all(time: Time) -> Vec<SceneEntityDeletion> {
    vec![SceneEntityDeletion { timestamp: time, kind: DELETE_ALL, id: String::new() }]
}

fn robot_body(robot: &RobotDraw, time: Time, style: &SceneStyle) -> SceneEntity {
    let cell = style.cell_m;
    let color = robot_color(robot.id);
    let diameter_m = style.robot_diameter_m();
    let mut body = SceneEntity::new(format!("robot_{}", robot.id), time);
    body.spheres.push(SizedPrimitive {
        pose: Pose::at(Vector3::at(robot.pos_m, diameter_m / 2.0)),
        size: Vector3::splat(diameter_m),
        color,
    });
    let text =
        if robot.waiting { format!("R{} waiting", robot.id) } else { format!("R{}", robot.id) };
    body.texts.push(label(robot.pos_m, 1.6 * diameter_m, text, color));
    if robot.waiting {
        // A flat halo makes a waiting robot visible from above without reading labels.
        body.cylinders.push(CylinderPrimitive {
            pose: Pose::at(Vector3::at(robot.pos_m, 0.05 * cell)),
            size: Vector3 { x: 2.0 * diameter_m, y: 2.0 * diameter_m, z: 0.1 * cell },
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: color.alpha(0.35),
        });
    }
    body.metadata.push(KeyValuePair { key: "waiting".into(), value: robot.waiting.to_string() });
    body
}

fn line(
    kind: u8,
    points_m: &[[f64; 2]],
    z_m: f64,
    thickness_px: f64,
    color: Color,
) -> LinePrimitive {
    LinePrimitive {
        kind,
        pose: Pose::at(Vector3::at([0.0, 0.0], 0.0)),
        thickness: thickness_px,
        scale_invariant: true,
        points: points_m.iter().map(|&p| Vector3::at(p, z_m)).collect(),
        color,
        colors: [],
        indices: [],
    }
}

fn label(at_m: [f64; 2], z_m: f64, text: String, color: Color) -> TextPrimitive {
    TextPrimitive {
        pose: Pose::at(Vector3::at(at_m, z_m)),
        billboard: true,
        font_size: 14.0,
        scale_invariant: true,
        color,
        text,
    }
}

/// `foxglove.FrameTransform`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameTransform {
    /// Time of the transform.
    pub timestamp: Time,
    /// Always [`MAP_FRAME`].
    pub parent_frame_id: &'static str,
    /// `robot_<k>`.
    pub child_frame_id: String,
    /// The robot's position.
    pub translation: Vector3,
    /// Identity: robots have no heading in this simulation.
    pub rotation: Quaternion,
}

/// `foxglove.FrameTransforms`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameTransforms {
    /// One transform per robot.
    pub transforms: Vec<FrameTransform>,
}

/// The `/tf` message for `frame`: `map` → `robot_<k>` at each robot's position.
pub fn frame_transforms(frame: &SceneFrame, time: Time) -> FrameTransforms {
    let transforms = frame
        .robots
        .iter()
        .map(|r| FrameTransform {
            timestamp: time,
            parent_frame_id: MAP_FRAME,
            child_frame_id: format!("robot_{}", r.id),
            translation: Vector3::at(r.pos_m, 0.0),
            rotation: Quaternion::IDENTITY,
        })
        .collect();
    FrameTransforms { transforms }
}

/// Severity of an `/events` line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventLevel {
    /// Routine: links, exchanges, windows kept.
    Info,
    /// Worth a look: missed windows, forced rendezvous.
    Warning,
    /// Something went wrong in the run.
    Error,
}

impl EventLevel {
    /// The `foxglove.LogLevel` value.
    fn code(self) -> u8 {
        match self {
            EventLevel::Info => 2,
            EventLevel::Warning => 3,
            EventLevel::Error => 4,
        }
    }
}

/// Name of the process in every `/events` line.
pub const EVENT_SOURCE: &str = "mace";

/// `foxglove.Log`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogMsg<'a> {
    /// Time of the event.
    pub timestamp: Time,
    /// `foxglove.LogLevel`.
    pub level: u8,
    /// The text.
    pub message: &'a str,
    /// Always [`EVENT_SOURCE`].
    pub name: &'static str,
    /// Empty: events do not come from a source line.
    pub file: &'static str,
    /// Zero.
    pub line: u32,
}

impl<'a> LogMsg<'a> {
    /// An event line.
    pub fn new(time: Time, level: EventLevel, message: &'a str) -> Self {
        Self {
            timestamp: time,
            level: level.code(),
            message,
            name: EVENT_SOURCE,
            file: "",
            line: 0,
        }
    }
}

/// Coverage after one step, as given to the writer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricsFrame<'a> {
    /// Fraction of explorable cells known free by any robot.
    pub global_coverage: f64,
    /// Fraction of explorable cells known free by every robot.
    pub shared_coverage: f64,
    /// Each robot's own fraction, by robot id.
    pub robot_coverage: &'a [f64],
    /// Number of live links.
    pub links: usize,
}

/// `mace.Metrics`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricsMsg<'a> {
    /// Time of the step.
    pub timestamp: Time,
    /// The step.
    pub step: u64,
    /// See [`MetricsFrame::global_coverage`].
    pub global_coverage: f64,
    /// See [`MetricsFrame::shared_coverage`].
    pub shared_coverage: f64,
    /// See [`MetricsFrame::robot_coverage`].
    pub robot_coverage: &'a [f64],
    /// See [`MetricsFrame::links`].
    pub links: usize,
}

impl<'a> MetricsMsg<'a> {
    /// The message for `frame` at `step` / `time`.
    pub fn new(time: Time, step: u64, frame: &MetricsFrame<'a>) -> Self {
        Self {
            timestamp: time,
            step,
            global_coverage: frame.global_coverage,
            shared_coverage: frame.shared_coverage,
            robot_coverage: frame.robot_coverage,
            links: frame.links,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mace_core::{Cell, GridGeometry};
    use serde_json::Value;

    /// A 4 x 3 truth grid with only the north-east corner cell (mace cell (3, 0)) occupied.
    fn ne_corner_truth() -> TruthGrid {
        let geom = GridGeometry::new(4, 3, 0.5, [10.0, -2.0]).unwrap();
        let mut truth = TruthGrid::filled(geom, Truth::Free);
        truth.set(geom.idx(Cell::new(3, 0)), Truth::Occupied);
        truth
    }

    fn decode(json: &[u8]) -> (Value, Vec<u8>) {
        let v: Value = serde_json::from_slice(json).unwrap();
        let data =
            base64::engine::general_purpose::STANDARD.decode(v["data"].as_str().unwrap()).unwrap();
        (v, data)
    }

    #[test]
    fn north_east_corner_lands_on_the_last_byte() {
        // Foxglove rows go +y from the pose origin, so the north row is the last one and
        // its east end is the very last byte.
        let mut enc = GridEncoder::default();
        let (v, data) = decode(enc.truth_json(&ne_corner_truth(), Time::from_ns(0)).unwrap());
        assert_eq!(data.len(), 12);
        assert_eq!(data[11], TRUTH_OCCUPIED);
        assert!(data[..11].iter().all(|&b| b == TRUTH_FREE));
        assert_eq!(v["column_count"], 4);
        assert_eq!(v["row_stride"], 4);
        assert_eq!(v["cell_stride"], 1);
        assert_eq!(v["cell_size"]["x"], 0.5);
        assert_eq!(v["pose"]["position"]["x"], 10.0);
        assert_eq!(v["pose"]["position"]["y"], -2.0);
        assert_eq!(v["pose"]["orientation"]["w"], 1.0);
        assert_eq!(v["frame_id"], MAP_FRAME);
    }

    #[test]
    fn every_cell_sits_where_cell_center_m_puts_it() {
        // Foxglove places byte i at corner (pose + (i % row_stride) / cell_stride * size.x,
        // i / row_stride * size.y); that cell's centre must be mace's cell centre.
        let geom = GridGeometry::new(5, 3, 0.25, [-1.0, 4.0]).unwrap();
        let cells: Vec<Belief> = (0..geom.len())
            .map(|i| [Belief::Unknown, Belief::Free, Belief::Occupied][i % 3])
            .collect();
        let belief = BeliefGrid::from_cells(geom, cells).unwrap();
        let mut enc = GridEncoder::default();
        let (v, data) = decode(enc.belief_json(&belief, Time::from_ns(0)).unwrap());
        let stride = v["row_stride"].as_u64().unwrap() as usize;
        let size = v["cell_size"]["x"].as_f64().unwrap();
        let origin = [
            v["pose"]["position"]["x"].as_f64().unwrap(),
            v["pose"]["position"]["y"].as_f64().unwrap(),
        ];
        for (i, &byte) in data.iter().enumerate() {
            let centre = [
                origin[0] + ((i % stride) as f64 + 0.5) * size,
                origin[1] + ((i / stride) as f64 + 0.5) * size,
            ];
            let cell = geom.world_to_cell(centre).expect("inside");
            assert_eq!(byte, belief_byte(belief.get(cell).unwrap()), "byte {i}");
        }
    }

    #[test]
    fn hand_written_grid_json_parses_with_padding() {
        // 4 x 2 = 8 cells: base64 needs one padding character.
        let geom = GridGeometry::new(4, 2, 1.0, [0.0, 0.0]).unwrap();
        let belief = BeliefGrid::unknown(geom);
        let mut enc = GridEncoder::default();
        let out = enc.belief_json(&belief, Time::from_ns(3)).unwrap();
        assert!(out.starts_with(b"{\"timestamp\":") && out.ends_with(b"=\"}"));
        let (v, data) = decode(out);
        assert_eq!(data, [BELIEF_UNKNOWN; 8]);
        assert!(v["data"].as_str().unwrap().ends_with('='));
        assert_eq!(v["timestamp"]["nsec"], 3);
        assert_eq!(v.as_object().unwrap().len(), 9, "the eight header fields and data");
    }

    #[test]
    fn incremental_base64_equals_a_fresh_encoding() {
        use rand::Rng as _;
        use rand_chacha::rand_core::SeedableRng as _;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut enc = GridEncoder::default();
        // Sizes that are and are not multiples of 3 and of a block, and changes of size.
        for (w, h) in [(7, 5), (31, 29), (64, 3), (31, 29), (200, 9)] {
            let geom = GridGeometry::new(w, h, 0.5, [1.0, 2.0]).unwrap();
            let mut belief = BeliefGrid::unknown(geom);
            for round in 0..12 {
                // None, one (first or last cell) or many changed cells.
                let changes = [0, 1, 1, geom.len() / 7][round % 4];
                for c in 0..changes {
                    let i = match (round, c) {
                        (1, _) => 0,
                        (2, _) => geom.len() - 1,
                        _ => rng.random_range(0..geom.len()),
                    };
                    let b =
                        [Belief::Free, Belief::Occupied, Belief::Unknown][rng.random_range(0..3)];
                    belief.set(i, b);
                }
                // Times of 1 to 13 digits, so the header changes length both ways.
                let time = Time::from_ns(7 * 10u64.pow([0, 12, 3, 9][round % 4]) + round as u64);
                let fresh = GridEncoder::default().belief_json(&belief, time).unwrap().to_vec();
                let incremental = enc.belief_json(&belief, time).unwrap();
                assert_eq!(
                    std::str::from_utf8(incremental).unwrap(),
                    std::str::from_utf8(&fresh).unwrap(),
                    "{w} x {h}, round {round}"
                );
            }
        }
    }

    #[test]
    fn short_floats_parse_back_to_the_same_value() {
        use rand::Rng as _;
        use rand_chacha::rand_core::SeedableRng as _;
        let text = |v: f64| {
            let mut out = Vec::new();
            write_json(&mut out, &v).unwrap();
            String::from_utf8(out).unwrap()
        };
        // The fast path, as serde_json itself would write these.
        for (v, want) in [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (0.5, "0.5"),
            (123.5, "123.5"),
            (-7.25, "-7.25"),
            (0.12, "0.12"),
            (0.001, "0.001"),
            (999_999_999.999, "999999999.999"),
        ] {
            assert_eq!(text(v), want, "{v}");
            assert_eq!(text(v), serde_json::to_string(&v).unwrap(), "{v}");
        }
        // Other values fall back to serde_json's own text.
        for v in [0.0001, 1.0 / 3.0, 1e9, 1e300, -2.5e-8, 0.1 + 0.2] {
            assert_eq!(text(v), serde_json::to_string(&v).unwrap(), "{v}");
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..20_000 {
            let n: i64 = rng.random_range(-2_000_000_000_000..2_000_000_000_000);
            let scale = [1.0, 10.0, 100.0, 1000.0, 20.0, 1e4][rng.random_range(0..6)];
            for v in [n as f64 / scale, n as f64 / scale * 0.05 + 0.025, rng.random::<f64>()] {
                // Rust's parser is correctly rounded (serde_json's may be off by one ulp
                // without its `float_roundtrip` feature).
                let back: f64 = text(v).parse().unwrap();
                assert_eq!(back.to_bits(), v.to_bits(), "{v} written as {}", text(v));
                // And it is the very text serde_json writes: the shortest that parses back.
                assert_eq!(text(v), serde_json::to_string(&v).unwrap(), "{v}");
            }
        }
    }

    #[test]
    fn belief_bytes_follow_the_documented_values() {
        assert_eq!(
            [Belief::Unknown, Belief::Free, Belief::Occupied].map(belief_byte),
            [BELIEF_UNKNOWN, BELIEF_FREE, BELIEF_OCCUPIED]
        );
    }

    #[test]
    fn encoder_reuse_gives_identical_output() {
        let mut enc = GridEncoder::default();
        let a = enc.truth_json(&ne_corner_truth(), Time::from_ns(7)).unwrap().to_vec();
        let b = enc.truth_json(&ne_corner_truth(), Time::from_ns(7)).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn time_splits_seconds_and_nanoseconds() {
        assert_eq!(Time::from_ns(2_500_000_001), Time { sec: 2, nsec: 500_000_001 });
    }

    fn frame() -> SceneFrame {
        SceneFrame {
            robots: vec![
                RobotDraw {
                    id: 0,
                    pos_m: [1.5, 2.5],
                    waiting: false,
                    plan: PlanDraw {
                        path_m: vec![[1.5, 2.5], [2.5, 2.5], [3.5, 3.5]],
                        target_m: Some([3.5, 3.5]),
                        frontiers_m: vec![[5.5, 5.5], [6.5, 1.5]],
                        regions_m: vec![[6.5, 5.5]],
                    },
                },
                RobotDraw { id: 1, pos_m: [8.5, 8.5], waiting: true, ..RobotDraw::default() },
            ],
            corridors: vec![CorridorDraw { a: 0, b: 1, points_m: vec![[4.5, 4.5], [5.5, 5.5]] }],
            links: vec![(0, 1)],
        }
    }

    fn ids(update: &SceneUpdate) -> Vec<&str> {
        update.entities.iter().map(|e| e.id.as_str()).collect()
    }

    #[test]
    fn scene_ids_are_stable_and_the_topic_is_cleared_first() {
        let style = SceneStyle { cell_m: 1.0 };
        let update = scene_update(&frame(), Time::from_ns(5), &style).unwrap();
        assert_eq!(ids(&update), ["robot_0", "robot_1", "links"]);
        assert_eq!(update.deletions.len(), 1);
        assert_eq!(update.deletions[0].kind, DELETE_ALL);
        let again = scene_update(&frame(), Time::from_ns(6), &style).unwrap();
        assert_eq!(ids(&update), ids(&again));
        // The link joins the two robots' positions.
        let link = &update.entities[2].lines[0];
        assert_eq!((link.points[0].x, link.points[1].x), (1.5, 8.5));
        // Robots differ in colour.
        assert_ne!(update.entities[0].spheres[0].color, update.entities[1].spheres[0].color);
        assert_eq!(update.entities[1].texts[0].text, "R1 waiting");
    }

    #[test]
    fn plans_and_corridors_hold_the_whole_picture_under_stable_ids() {
        let style = SceneStyle { cell_m: 1.0 };
        let f = frame();
        let update = plan_update(&f.robots[0], Time::from_ns(5), &style);
        assert_eq!(ids(&update), ["robot_0/path", "robot_0/target"]);
        assert_eq!(update.deletions[0].kind, DELETE_ALL);
        assert_eq!(update.entities[0].lines[0].points.len(), 3);
        let known = frontiers_update(&f.robots[0], Time::from_ns(5), &style);
        assert_eq!(ids(&known), ["robot_0/frontiers", "robot_0/regions"]);
        assert_eq!(known.deletions[0].kind, DELETE_ALL);
        assert_eq!(known.entities[0].spheres.len(), 2);
        assert_eq!(known.entities[1].cubes.len(), 1);
        // A robot without a plan clears its topics.
        for cleared in [
            plan_update(&f.robots[1], Time::from_ns(6), &style),
            frontiers_update(&f.robots[1], Time::from_ns(6), &style),
        ] {
            assert!(cleared.entities.is_empty());
            assert_eq!(cleared.deletions.len(), 1);
        }
        let corridors = corridors_update(&f.corridors, Time::from_ns(5), &style);
        assert_eq!(ids(&corridors), ["corridor_0_1"]);
        assert_eq!(corridors.entities[0].spheres.len(), 2);
        assert_eq!(corridors.entities[0].texts[0].text, "C0-1");
        assert_eq!(corridors.deletions[0].kind, DELETE_ALL);
    }

    #[test]
    fn links_and_corridors_to_unknown_robots_are_reported() {
        let style = SceneStyle { cell_m: 1.0 };
        let mut f = frame();
        f.links.push((1, 7));
        let err = scene_update(&f, Time::from_ns(0), &style).unwrap_err();
        assert_eq!(err.to_string(), "link 1-7 names robot 7, which is not in the frame");
        let mut f = frame();
        f.corridors[0].b = 4;
        let err = scene_update(&f, Time::from_ns(0), &style).unwrap_err();
        assert_eq!(err.to_string(), "corridor 0-4 names robot 4, which is not in the frame");
    }

    #[test]
    fn transforms_place_each_robot_frame() {
        let tf = frame_transforms(&frame(), Time::from_ns(0));
        assert_eq!(tf.transforms.len(), 2);
        assert_eq!(tf.transforms[1].child_frame_id, "robot_1");
        assert_eq!(tf.transforms[1].translation, Vector3 { x: 8.5, y: 8.5, z: 0.0 });
    }

    #[test]
    fn unused_primitive_lists_serialise_as_empty_arrays() {
        let e = SceneEntity::new("x".into(), Time::from_ns(0));
        let v = serde_json::to_value(&e).unwrap();
        assert_eq!(v["arrows"], serde_json::json!([]));
        assert_eq!(v["models"], serde_json::json!([]));
    }
}
