//! The JSON instance format of `mace vop solve`, parsed from a string (no file I/O here) and
//! written back, so a VOP the simulation solved can be dumped and replayed.
//!
//! ```json
//! {
//!   "source": 0,
//!   "sinks": [3, 4],
//!   "budget": 42.0,
//!   "prizes": [0, 5.5, 2, 0, 0],
//!   "coordinates": [[0, 0], [10, 2], [5, 9], [20, 0], [21, 1]],
//!   "slack": 5.0,
//!   "max_sinks": 3
//! }
//! ```
//!
//! - `source` (node index), `sinks` (one or more node indices), `budget` (a number, in the
//!   unit of the distances) and `prizes` (one non-negative number per node, `0` on the source
//!   and the sinks) are required.
//! - Exactly one of `distances` (an `n × n` symmetric matrix of rows; `null` = unreachable,
//!   as JSON has no infinity) and `coordinates` (`[x, y]` per node; Euclidean distances).
//! - `slack` (optional, ≥ 0): if present, the solver applies the slack fallback of SPEC §6
//!   ([`super::plan_detour`]); if absent, only a route within budget is accepted.
//! - `max_sinks` (optional, ≥ 1, default 3): see [`super::SolveOptions::max_sinks`].
//!
//! Unknown fields are refused. Syntax, type, missing-field and unknown-field errors carry
//! serde_json's message with line and column; semantic errors name the field
//! ([`VopError`]).

use super::{SolveOptions, VopError, VopInstance};
use serde::{Deserialize, Serialize};

/// A parsed instance file: the instance plus the solver settings it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct InstanceFile {
    /// The validated problem.
    pub instance: VopInstance,
    /// Solver options (`max_sinks`).
    pub options: SolveOptions,
    /// Slack for the fallback, if the file asks for it.
    pub slack: Option<f64>,
}

/// The file's shape, before validation.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawInstance {
    source: usize,
    sinks: Vec<usize>,
    budget: f64,
    prizes: Vec<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    distances: Option<Vec<Vec<Option<f64>>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    coordinates: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    slack: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    max_sinks: Option<usize>,
}

/// Parses and validates a JSON instance (format in the module doc).
///
/// # Errors
/// [`VopError::Json`] for malformed JSON, a missing, unknown or mistyped field;
/// [`VopError::Geometry`] unless exactly one of `distances` and `coordinates` is given;
/// [`VopError::BadSlack`], [`VopError::ZeroMaxSinks`]; otherwise whatever
/// [`VopInstance::from_rows`] / [`VopInstance::from_coordinates`] report.
pub fn parse_instance(text: &str) -> Result<InstanceFile, VopError> {
    let raw: RawInstance = serde_json::from_str(text).map_err(|e| VopError::Json(e.to_string()))?;
    let instance = match (raw.distances, raw.coordinates) {
        (Some(rows), None) => {
            let rows: Vec<Vec<f64>> = rows
                .into_iter()
                .map(|r| r.into_iter().map(|d| d.unwrap_or(f64::INFINITY)).collect())
                .collect();
            VopInstance::from_rows(&rows, raw.source, raw.sinks, raw.prizes, raw.budget)?
        }
        (None, Some(points)) => {
            VopInstance::from_coordinates(&points, raw.source, raw.sinks, raw.prizes, raw.budget)?
        }
        (Some(_), Some(_)) => return Err(VopError::Geometry("both")),
        (None, None) => return Err(VopError::Geometry("neither")),
    };
    if let Some(slack) = raw.slack
        && !(slack.is_finite() && slack >= 0.0)
    {
        return Err(VopError::BadSlack(slack));
    }
    let options = match raw.max_sinks {
        Some(0) => return Err(VopError::ZeroMaxSinks),
        Some(max_sinks) => SolveOptions { max_sinks },
        None => SolveOptions::default(),
    };
    Ok(InstanceFile { instance, options, slack: raw.slack })
}

impl InstanceFile {
    /// Writes the file back as JSON, always in the `distances` form (`null` for
    /// unreachable). Parsing the output gives the same instance, up to one ulp per distance
    /// (serde_json's default float parser is not exactly round-tripping).
    pub fn to_json(&self) -> String {
        let inst = &self.instance;
        let n = inst.len();
        let rows = (0..n)
            .map(|i| (0..n).map(|j| Some(inst.dist(i, j)).filter(|d| d.is_finite())).collect())
            .collect();
        let raw = RawInstance {
            source: inst.source(),
            sinks: inst.sinks().to_vec(),
            budget: inst.budget(),
            prizes: inst.prizes().to_vec(),
            distances: Some(rows),
            coordinates: None,
            slack: self.slack,
            max_sinks: (self.options != SolveOptions::default()).then_some(self.options.max_sinks),
        };
        // Serialising plain numbers, vectors and options cannot fail; an infinite budget
        // is the one non-JSON value, and serde_json writes it as `null`, which the parser
        // then refuses with a clear message rather than misreading it.
        serde_json::to_string(&raw).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"{
      "source": 0,
      "sinks": [3, 4],
      "budget": 42.0,
      "prizes": [0, 5.5, 2, 0, 0],
      "coordinates": [[0, 0], [10, 2], [5, 9], [20, 0], [21, 1]],
      "slack": 5.0,
      "max_sinks": 3
    }"#;

    #[test]
    fn parses_the_documented_example() {
        let file = parse_instance(EXAMPLE).unwrap();
        assert_eq!(file.instance.len(), 5);
        assert_eq!(file.instance.sinks(), &[3, 4]);
        assert_eq!(file.slack, Some(5.0));
        assert_eq!(file.options.max_sinks, 3);
        assert_eq!(file.instance.dist(0, 3), 20.0);
        assert_eq!(file.instance.prize_nodes(), &[1, 2]);
    }

    #[test]
    fn distances_with_null_as_unreachable() {
        let text = r#"{"source": 0, "sinks": [2], "budget": 10, "prizes": [0, 1, 0],
            "distances": [[0, 2, null], [2, 0, 3], [null, 3, 0]]}"#;
        let file = parse_instance(text).unwrap();
        assert_eq!(file.instance.dist(0, 2), f64::INFINITY);
        assert_eq!(file.slack, None);
        assert_eq!(file.options, SolveOptions::default());
    }

    /// Same instance up to the last bit of each distance (serde_json's default float
    /// parser may be off by one ulp).
    fn assert_same(a: &InstanceFile, b: &InstanceFile) {
        let (x, y) = (&a.instance, &b.instance);
        assert_eq!((x.source(), x.sinks(), x.prizes()), (y.source(), y.sinks(), y.prizes()));
        assert_eq!((x.budget(), a.slack, a.options), (y.budget(), b.slack, b.options));
        assert_eq!(x.len(), y.len());
        for i in 0..x.len() {
            for j in 0..x.len() {
                let (p, q) = (x.dist(i, j), y.dist(i, j));
                assert!(p == q || (p - q).abs() <= 1e-14 * p.abs(), "[{i}][{j}]: {p} vs {q}");
            }
        }
    }

    #[test]
    fn round_trips_through_to_json() {
        let file = parse_instance(EXAMPLE).unwrap();
        assert_same(&parse_instance(&file.to_json()).unwrap(), &file);
        let text = r#"{"source": 0, "sinks": [2], "budget": 10, "prizes": [0, 1, 0],
            "distances": [[0, 2, null], [2, 0, 3], [null, 3, 0]], "max_sinks": 1}"#;
        let file = parse_instance(text).unwrap();
        assert_eq!(parse_instance(&file.to_json()).unwrap(), file);
    }

    #[test]
    fn errors_name_the_field() {
        let msg = |text: &str| parse_instance(text).unwrap_err().to_string();
        let base = r#""source": 0, "sinks": [1], "budget": 5, "prizes": [0, 0]"#;
        let coords = r#""coordinates": [[0, 0], [1, 0]]"#;

        let m = msg(&format!("{{{base}, {coords}, \"colour\": 1}}"));
        assert!(m.contains("unknown field `colour`"), "{m}");
        let m = msg(r#"{"source": 0, "sinks": [1], "prizes": [0, 0]}"#);
        assert!(m.contains("missing field `budget`"), "{m}");
        let m = msg(&format!("{{{base}}}"));
        assert_eq!(m, "give exactly one of `distances` and `coordinates`, found neither");
        let m = msg(&format!("{{{base}, {coords}, \"distances\": [[0, 1], [1, 0]]}}"));
        assert!(m.ends_with("found both"), "{m}");
        let m = msg(&format!("{{{base}, {coords}, \"slack\": -1}}"));
        assert_eq!(m, "slack is -1; slack must be ≥ 0");
        let m = msg(&format!("{{{base}, {coords}, \"max_sinks\": 0}}"));
        assert_eq!(m, "max_sinks is 0; at least one sink must be tried");
        let m = msg(r#"{"source": 0, "sinks": [7], "budget": 5, "prizes": [0, 0],
            "coordinates": [[0, 0], [1, 0]]}"#);
        assert_eq!(m, "sink 7 out of range (2 nodes)");
        let m = msg(r#"{"source": 0, "sinks": [1], "budget": 5, "prizes": [0, 0, 1],
            "coordinates": [[0, 0], [1, 0]]}"#);
        assert_eq!(m, "prizes has 3 entries, expected 2");
        let m = msg(r#"{"source": 0, "sinks": [1], "budget": 5, "prizes": [0, 0],
            "distances": [[0, 1], [1]]}"#);
        assert_eq!(m, "distances row 1 has 1 entries, expected 2");
        let m = msg(r#"{"source": 0, "sinks": [1], "budget": "lots", "prizes": [0, 0]}"#);
        assert!(m.starts_with("bad JSON: invalid type") && m.contains("line 1"), "{m}");
        let m = msg("{\"source\": 0,");
        assert!(m.starts_with("bad JSON: "), "{m}");
    }
}
