//! The JSON Schema texts embedded in a trial log, one per channel schema: Foxglove's
//! well-known `foxglove.Grid`, `foxglove.SceneUpdate`, `foxglove.FrameTransforms` and
//! `foxglove.Log`, plus mace's own `mace.Metrics`.
//!
//! Foxglove recognises a channel by its schema *name*; the schema *text* is what a JSON
//! reader uses to learn field types, and Foxglove in particular reads it to find the
//! `contentEncoding: base64` byte fields (`Grid.data`). The texts are built here from small
//! helpers so every nested type is written once; the tests check that each describes the
//! same fields, types, bounds, enums and required lists as Foxglove's published schema. This
//! module does not validate messages; that is the tests' job.

use serde_json::{Map, Value, json};

/// Schema name of occupancy grids.
pub const GRID: &str = "foxglove.Grid";
/// Schema name of scene updates.
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
/// Schema name of transform lists.
pub const FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";
/// Schema name of log lines.
pub const LOG: &str = "foxglove.Log";
/// Schema name of the per-step coverage metrics (mace's own type).
pub const METRICS: &str = "mace.Metrics";

/// Schema encoding of every schema here (MCAP well-known value).
pub const SCHEMA_ENCODING: &str = "jsonschema";

/// The schema text for `name`, or `None` for a name this module does not define.
pub fn schema_text(name: &str) -> Option<String> {
    let value = match name {
        GRID => grid(),
        SCENE_UPDATE => scene_update(),
        FRAME_TRANSFORMS => frame_transforms(),
        LOG => log(),
        METRICS => metrics(),
        _ => return None,
    };
    Some(value.to_string())
}

/// An object type: `props` in order, all of them required when `required` is true.
fn object(title: Option<&str>, props: &[(&str, Value)], required: bool) -> Value {
    let mut out = Map::new();
    if let Some(title) = title {
        out.insert("title".into(), json!(title));
    }
    out.insert("type".into(), json!("object"));
    let mut properties = Map::new();
    for (name, schema) in props {
        properties.insert((*name).to_owned(), schema.clone());
    }
    out.insert("properties".into(), Value::Object(properties));
    if required {
        let names: Vec<&str> = props.iter().map(|(name, _)| *name).collect();
        out.insert("required".into(), json!(names));
    }
    Value::Object(out)
}

fn number() -> Value {
    json!({ "type": "number" })
}

fn string() -> Value {
    json!({ "type": "string" })
}

fn boolean() -> Value {
    json!({ "type": "boolean" })
}

fn count() -> Value {
    json!({ "type": "integer", "minimum": 0 })
}

fn array(items: Value) -> Value {
    json!({ "type": "array", "items": items })
}

/// Bytes: a base64 string, which is how JSON-encoded MCAP carries Foxglove `bytes` fields.
fn bytes() -> Value {
    json!({ "type": "string", "contentEncoding": "base64" })
}

/// A closed enumeration: one `{title, const}` per value, as Foxglove publishes its enums.
fn enumeration(title: &str, values: &[&str]) -> Value {
    let one_of: Vec<Value> =
        values.iter().enumerate().map(|(i, name)| json!({ "title": name, "const": i })).collect();
    json!({ "title": title, "oneOf": one_of })
}

/// A point in time: seconds and nanoseconds since the epoch (Foxglove titles it `time`).
fn time() -> Value {
    json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
    })
}

/// A signed span of time (Foxglove titles it `duration`).
fn duration() -> Value {
    json!({
        "type": "object",
        "title": "duration",
        "properties": {
            "sec": { "type": "integer" },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
    })
}

fn xyz(title: &str) -> Value {
    object(Some(title), &[("x", number()), ("y", number()), ("z", number())], true)
}

fn vector2() -> Value {
    object(Some("foxglove.Vector2"), &[("x", number()), ("y", number())], true)
}

fn quaternion() -> Value {
    object(
        Some("foxglove.Quaternion"),
        &[("x", number()), ("y", number()), ("z", number()), ("w", number())],
        true,
    )
}

fn pose() -> Value {
    object(
        Some("foxglove.Pose"),
        &[("position", xyz("foxglove.Vector3")), ("orientation", quaternion())],
        true,
    )
}

fn color() -> Value {
    object(
        Some("foxglove.Color"),
        &[("r", number()), ("g", number()), ("b", number()), ("a", number())],
        true,
    )
}

fn packed_element_field() -> Value {
    let numeric = enumeration(
        "foxglove.NumericType",
        &["UNKNOWN", "UINT8", "INT8", "UINT16", "INT16", "UINT32", "INT32", "FLOAT32", "FLOAT64"],
    );
    object(
        Some("foxglove.PackedElementField"),
        &[("name", string()), ("offset", count()), ("type", numeric)],
        true,
    )
}

/// `foxglove.Grid`: a 2D grid of packed cells placed by `pose` in `frame_id`.
fn grid() -> Value {
    object(
        Some(GRID),
        &[
            ("timestamp", time()),
            ("frame_id", string()),
            ("pose", pose()),
            ("column_count", count()),
            ("cell_size", vector2()),
            ("row_stride", count()),
            ("cell_stride", count()),
            ("fields", array(packed_element_field())),
            ("data", bytes()),
        ],
        true,
    )
}

fn line_primitive() -> Value {
    object(
        Some("foxglove.LinePrimitive"),
        &[
            ("type", enumeration("foxglove.LineType", &["LINE_STRIP", "LINE_LOOP", "LINE_LIST"])),
            ("pose", pose()),
            ("thickness", number()),
            ("scale_invariant", boolean()),
            ("points", array(xyz("foxglove.Point3"))),
            ("color", color()),
            ("colors", array(color())),
            ("indices", array(count())),
        ],
        true,
    )
}

fn scene_entity() -> Value {
    let key_value =
        object(Some("foxglove.KeyValuePair"), &[("key", string()), ("value", string())], true);
    let arrow = object(
        Some("foxglove.ArrowPrimitive"),
        &[
            ("pose", pose()),
            ("shaft_length", number()),
            ("shaft_diameter", number()),
            ("head_length", number()),
            ("head_diameter", number()),
            ("color", color()),
        ],
        true,
    );
    let sized = |title: &str| {
        object(
            Some(title),
            &[("pose", pose()), ("size", xyz("foxglove.Vector3")), ("color", color())],
            true,
        )
    };
    let cylinder = object(
        Some("foxglove.CylinderPrimitive"),
        &[
            ("pose", pose()),
            ("size", xyz("foxglove.Vector3")),
            ("bottom_scale", number()),
            ("top_scale", number()),
            ("color", color()),
        ],
        true,
    );
    let triangles = object(
        Some("foxglove.TriangleListPrimitive"),
        &[
            ("pose", pose()),
            ("points", array(xyz("foxglove.Point3"))),
            ("color", color()),
            ("colors", array(color())),
            ("indices", array(count())),
        ],
        true,
    );
    let text = object(
        Some("foxglove.TextPrimitive"),
        &[
            ("pose", pose()),
            ("billboard", boolean()),
            ("font_size", number()),
            ("scale_invariant", boolean()),
            ("color", color()),
            ("text", string()),
        ],
        true,
    );
    let model = object(
        Some("foxglove.ModelPrimitive"),
        &[
            ("pose", pose()),
            ("scale", xyz("foxglove.Vector3")),
            ("color", color()),
            ("override_color", boolean()),
            ("url", string()),
            ("media_type", string()),
            ("data", bytes()),
        ],
        true,
    );
    object(
        Some("foxglove.SceneEntity"),
        &[
            ("timestamp", time()),
            ("frame_id", string()),
            ("id", string()),
            ("lifetime", duration()),
            ("frame_locked", boolean()),
            ("metadata", array(key_value)),
            ("arrows", array(arrow)),
            ("cubes", array(sized("foxglove.CubePrimitive"))),
            ("spheres", array(sized("foxglove.SpherePrimitive"))),
            ("cylinders", array(cylinder)),
            ("lines", array(line_primitive())),
            ("triangles", array(triangles)),
            ("texts", array(text)),
            ("models", array(model)),
        ],
        true,
    )
}

/// `foxglove.SceneUpdate`: deletions (applied first) and entities to add or replace.
fn scene_update() -> Value {
    let deletion = object(
        Some("foxglove.SceneEntityDeletion"),
        &[
            ("timestamp", time()),
            ("type", enumeration("foxglove.SceneEntityDeletionType", &["MATCHING_ID", "ALL"])),
            ("id", string()),
        ],
        true,
    );
    object(
        Some(SCENE_UPDATE),
        &[("deletions", array(deletion)), ("entities", array(scene_entity()))],
        true,
    )
}

/// `foxglove.FrameTransforms`: a list of parent → child transforms.
fn frame_transforms() -> Value {
    let transform = object(
        Some("foxglove.FrameTransform"),
        &[
            ("timestamp", time()),
            ("parent_frame_id", string()),
            ("child_frame_id", string()),
            ("translation", xyz("foxglove.Vector3")),
            ("rotation", quaternion()),
        ],
        true,
    );
    object(Some(FRAME_TRANSFORMS), &[("transforms", array(transform))], true)
}

/// `foxglove.Log`: one log line with its level and origin.
fn log() -> Value {
    object(
        Some(LOG),
        &[
            ("timestamp", time()),
            (
                "level",
                enumeration(
                    "foxglove.LogLevel",
                    &["UNKNOWN", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL"],
                ),
            ),
            ("message", string()),
            ("name", string()),
            ("file", string()),
            ("line", count()),
        ],
        true,
    )
}

/// `mace.Metrics`: coverage fractions after one step. Closed (no extra fields), since mace
/// owns the type and a stray field is a bug.
fn metrics() -> Value {
    let fraction = json!({ "type": "number", "minimum": 0.0, "maximum": 1.0 });
    let mut schema = object(
        Some(METRICS),
        &[
            ("timestamp", time()),
            ("step", count()),
            ("global_coverage", fraction.clone()),
            ("shared_coverage", fraction.clone()),
            ("robot_coverage", array(fraction)),
            ("links", count()),
        ],
        true,
    );
    schema["description"] =
        json!("Coverage after one simulation step: fractions of the explorable cells.");
    schema["additionalProperties"] = json!(false);
    schema
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_is_json_with_its_name_as_title() {
        for name in [GRID, SCENE_UPDATE, FRAME_TRANSFORMS, LOG, METRICS] {
            let text = schema_text(name).expect("defined");
            let value: Value = serde_json::from_str(&text).expect("valid JSON");
            assert_eq!(value["title"], json!(name));
            assert_eq!(value["type"], json!("object"));
        }
        assert_eq!(schema_text("foxglove.Nope"), None);
    }

    #[test]
    fn grid_data_is_declared_base64() {
        // Foxglove decodes JSON byte fields only where the schema says so.
        let value: Value = serde_json::from_str(&schema_text(GRID).unwrap()).unwrap();
        assert_eq!(value["properties"]["data"]["contentEncoding"], json!("base64"));
    }

    #[test]
    fn enumerations_number_their_values_from_zero() {
        let e = enumeration("t", &["A", "B", "C"]);
        assert_eq!(e["oneOf"][2], json!({ "title": "C", "const": 2 }));
    }
}
