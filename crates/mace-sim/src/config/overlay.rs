//! Configs assembled in layers: a base [`SimConfig`] (a shipped map's own config or the
//! size-scaled defaults), then YAML overlays and single `key.path=value` assignments. The
//! layers are merged as YAML values — a field a layer gives wins, every other field keeps
//! the value below it — and the result is deserialized (unknown fields rejected) and
//! validated once, at [`ConfigOverlay::finish`].
//!
//! `comm` is a tagged section (`model` plus that model's fields): a layer that keeps the
//! model merges field by field; a layer that names another model starts `comm` again from
//! that model's defaults (none for `disk`, whose `range_m` must then be given).
//!
//! Every error names the dotted path of the field at fault; errors found in a file's own
//! text carry its line and column, and unknown names come with the nearest valid one.

use super::{ConfigError, SimConfig};
use mace_core::comm::CommModel;
use serde_yaml::{Mapping, Value};

/// A config being assembled from a base and layers.
#[derive(Debug, Clone)]
pub struct ConfigOverlay {
    /// The merged YAML value so far.
    value: Value,
    /// The leaf paths each applied layer gave, in order.
    layers: Vec<Vec<String>>,
}

impl ConfigOverlay {
    /// Starts from `base`: every field present, as [`SimConfig::to_yaml`] writes it.
    pub fn new(base: &SimConfig) -> Self {
        let value = serde_yaml::to_value(base).unwrap_or(Value::Mapping(Mapping::new()));
        Self { value, layers: Vec::new() }
    }

    /// Applies a YAML document: the fields it gives replace those below. Returns the dotted
    /// paths of the fields it gave. An empty document changes nothing.
    ///
    /// # Errors
    /// A syntax error, a value of the wrong type or an unknown field, with the path and the
    /// line and column in `text` where it is known. Nothing is applied then.
    pub fn apply_yaml(&mut self, text: &str) -> Result<Vec<String>, ConfigError> {
        let overlay: Value = serde_yaml::from_str(text).map_err(|e| from_serde(&e, true))?;
        let overlay = match overlay {
            Value::Null => Value::Mapping(Mapping::new()),
            Value::Mapping(m) => Value::Mapping(m),
            other => {
                return Err(ConfigError::new(
                    "",
                    format!(
                        "expected a mapping of config fields such as `team_size: 5`, got {} \
                         (is this a config file? see docs/config.md)",
                        kind_of(&other)
                    ),
                ));
            }
        };
        // The file on its own, read as a whole config: this catches wrong types and unknown
        // fields with their place in the file. Only a `comm` section that relies on the
        // layer below (no `model`, or a model's fields left out) fails here for lack of a
        // field; the merged value is checked again below.
        if let Err(e) = serde_yaml::from_str::<SimConfig>(text) {
            let err = from_serde(&e, true);
            if !err.problem.starts_with("missing field") {
                return Err(self.with_suggestion(err));
            }
        }
        self.check_keys(&overlay, "")?;
        let leaves = leaf_paths(&overlay);
        merge(&mut self.value, overlay, "");
        self.layers.push(leaves.clone());
        Ok(leaves)
    }

    /// Applies `key.path=value`, the value read as YAML (`5`, `0.5`, `true`, `disk`, or a
    /// flow mapping such as `{model: disk, range_m: 80}`). Returns the path.
    ///
    /// # Errors
    /// No `=`, an empty or unknown path (with the nearest valid one), a path through a
    /// field that holds a value, or a value that is not YAML. Nothing is applied then.
    pub fn apply_set(&mut self, assignment: &str) -> Result<String, ConfigError> {
        let Some((path, text)) = assignment.split_once('=') else {
            return Err(ConfigError::new(
                "",
                format!("`{assignment}`: expected KEY.PATH=VALUE, e.g. windows.interval_steps=300"),
            ));
        };
        let path = path.trim();
        let segments: Vec<&str> = path.split('.').collect();
        if segments.iter().any(|s| s.is_empty()) {
            return Err(ConfigError::new(path, "not a field path (empty segment)"));
        }
        let value: Value = serde_yaml::from_str(text)
            .map_err(|e| ConfigError::new(path, format!("value `{text}` is not YAML: {e}")))?;
        // The assignment as a nested mapping, then checked like a file's keys.
        let mut overlay = value;
        for seg in segments.iter().rev() {
            let mut m = Mapping::new();
            m.insert(Value::String((*seg).to_string()), overlay);
            overlay = Value::Mapping(m);
        }
        self.check_keys(&overlay, "")?;
        merge(&mut self.value, overlay, "");
        self.layers.push(vec![path.to_string()]);
        Ok(path.to_string())
    }

    /// The index of the last applied layer that gave `field`, a field inside it or a
    /// section holding it (any `comm` field for a `comm` field, since a layer that switches
    /// the model resets the section); `None` when the value comes from the base.
    pub fn layer_of(&self, field: &str) -> Option<usize> {
        let in_comm = |p: &str| p == "comm" || p.starts_with("comm.");
        let related = |leaf: &str| {
            // A `comm` field may come from a layer that switched the model.
            (in_comm(leaf) && in_comm(field))
                || leaf == field
                || leaf.strip_prefix(field).is_some_and(|r| r.starts_with('.'))
                || field.strip_prefix(leaf).is_some_and(|r| r.starts_with('.'))
        };
        self.layers.iter().rposition(|leaves| leaves.iter().any(|l| related(l)))
    }

    /// The merged config, deserialized and validated.
    ///
    /// # Errors
    /// A field the layers together leave wrong: a missing `comm` field after a model
    /// change, a wrong type, or a value [`SimConfig::validate`] rejects. Use
    /// [`Self::layer_of`] on the error's field to say which layer gave it.
    pub fn finish(&self) -> Result<SimConfig, ConfigError> {
        let text = serde_yaml::to_string(&self.value).unwrap_or_default();
        let cfg: SimConfig = serde_yaml::from_str(&text).map_err(|e| {
            let mut err = self.with_suggestion(from_serde(&e, false));
            // An internally tagged enum reports its missing fields without the section.
            if let Some(name) = missing_field_name(&err.problem)
                && err.field.is_empty()
                && all_comm_fields().iter().any(|f| f == name)
            {
                err.field = format!("comm.{name}");
                err.problem = format!(
                    "missing (the `{}` model needs it)",
                    self.comm_model().unwrap_or_default()
                );
            }
            err
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Every field path a layer may give under the current `comm.model`, sections included,
    /// in the order a config file lists them.
    pub fn known_paths(&self) -> Vec<String> {
        let mut out = Vec::new();
        self.collect_paths(&self.value, "", &mut out);
        out
    }

    fn collect_paths(&self, v: &Value, prefix: &str, out: &mut Vec<String>) {
        for key in self.children(v, prefix) {
            let path = join(prefix, &key);
            out.push(path.clone());
            if let Some(child) = v.get(key.as_str())
                && child.is_mapping()
            {
                self.collect_paths(child, &path, out);
            }
        }
    }

    /// The `model` currently in effect for `comm`.
    fn comm_model(&self) -> Option<String> {
        self.value.get("comm")?.get("model")?.as_str().map(str::to_string)
    }

    /// The keys a layer may give inside the section at `path`, whose merged value is `v`.
    fn children(&self, v: &Value, path: &str) -> Vec<String> {
        if path == "comm" {
            let model = v.get("model").and_then(Value::as_str).unwrap_or_default();
            let mut keys = vec!["model".to_string()];
            keys.extend(comm_fields(model).unwrap_or_default());
            return keys;
        }
        match v {
            Value::Mapping(m) => m.keys().filter_map(|k| k.as_str().map(str::to_string)).collect(),
            _ => Vec::new(),
        }
    }

    /// Fails on the first key of `overlay` (a section at `prefix`) that is not a field
    /// there, naming the nearest valid path.
    fn check_keys(&self, overlay: &Value, prefix: &str) -> Result<(), ConfigError> {
        let Value::Mapping(m) = overlay else { return Ok(()) };
        let here = if prefix.is_empty() { Some(&self.value) } else { lookup(&self.value, prefix) };
        let Some(here) = here else { return Ok(()) };
        // A layer that switches `comm.model` is checked against the new model's fields.
        let switched;
        let here = if prefix == "comm"
            && let Some(model) = m.get("model").and_then(Value::as_str)
        {
            switched = comm_defaults(model).map_or_else(
                || {
                    let mut t = Mapping::new();
                    t.insert("model".into(), model.into());
                    Value::Mapping(t)
                },
                Value::Mapping,
            );
            &switched
        } else {
            here
        };
        let valid = self.children(here, prefix);
        for (k, v) in m {
            let Some(key) = k.as_str() else {
                return Err(ConfigError::new(
                    prefix,
                    format!("field names must be text, got {k:?}"),
                ));
            };
            let path = join(prefix, key);
            if !valid.iter().any(|f| f == key) {
                return Err(self.unknown(&path));
            }
            if path == "comm.model" {
                let name = v.as_str().unwrap_or_default();
                if comm_fields(name).is_none() {
                    let models: Vec<String> = comm_samples()
                        .iter()
                        .filter_map(|s| serde_yaml::to_value(s).ok())
                        .filter_map(|s| s.get("model").and_then(Value::as_str).map(String::from))
                        .collect();
                    let hint = nearest(name, &models)
                        .map(|m| format!("; did you mean `{m}`?"))
                        .unwrap_or_default();
                    return Err(ConfigError::new(
                        &path,
                        format!("unknown model `{name}` (expected {}){hint}", models.join(", ")),
                    ));
                }
            }
            let child = here.get(key);
            match (child, v) {
                (Some(c), Value::Mapping(_)) if c.is_mapping() || path == "comm" => {
                    self.check_keys(v, &path)?;
                }
                (Some(c), Value::Mapping(_)) if !c.is_mapping() && !c.is_null() => {
                    return Err(ConfigError::new(
                        &path,
                        format!("is a single value ({}), not a section with fields", kind_of(c)),
                    ));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// "unknown field" for `path`, with the nearest known path.
    fn unknown(&self, path: &str) -> ConfigError {
        let known = self.known_paths();
        let problem = match nearest(path, &known) {
            Some(best) => format!("unknown field; did you mean `{best}`?"),
            None => "unknown field".to_string(),
        };
        ConfigError::new(path, problem)
    }

    /// Turns serde's "unknown field `k`, expected one of …" into the full path of `k` and
    /// the nearest valid name.
    fn with_suggestion(&self, err: ConfigError) -> ConfigError {
        let Some(rest) = err.problem.strip_prefix("unknown field `") else { return err };
        let Some(key) = rest.split('`').next() else { return err };
        let path = join(&err.field, key);
        ConfigError { at: err.at, ..self.unknown(&path) }
    }
}

/// The fields of the communication model `model` (without `model`), or `None` for a name
/// that is not a model.
fn comm_fields(model: &str) -> Option<Vec<String>> {
    comm_samples().into_iter().find_map(|sample| {
        let v = serde_yaml::to_value(sample).ok()?;
        (v.get("model")?.as_str()? == model).then(|| {
            v.as_mapping()
                .map(|m| {
                    m.keys().filter_map(Value::as_str).filter(|k| *k != "model").map(String::from)
                })
                .into_iter()
                .flatten()
                .collect()
        })
    })
}

/// The fields of every communication model.
fn all_comm_fields() -> Vec<String> {
    let mut all: Vec<String> = Vec::new();
    for sample in comm_samples() {
        if let Ok(v) = serde_yaml::to_value(sample)
            && let Some(m) = v.get("model").and_then(Value::as_str)
        {
            for f in comm_fields(m).unwrap_or_default() {
                if !all.contains(&f) {
                    all.push(f);
                }
            }
        }
    }
    all
}

/// One value of each communication model, with its documented defaults.
fn comm_samples() -> [CommModel; 3] {
    // Exhaustive on purpose: a new model must be added to the list below.
    match CommModel::default() {
        CommModel::LineOfSight { .. } | CommModel::Disk { .. } | CommModel::Attenuation { .. } => {}
    }
    [CommModel::default(), CommModel::Disk { range_m: 0.0 }, CommModel::attenuation_default()]
}

/// What `comm` starts from when a layer switches to `model`: its defaults (`disk` has none
/// but its name). `None` for an unknown model.
fn comm_defaults(model: &str) -> Option<Mapping> {
    comm_fields(model)?;
    let mut m = Mapping::new();
    m.insert("model".into(), model.into());
    if model != "disk"
        && let Some(sample) = comm_samples().into_iter().find(|s| {
            serde_yaml::to_value(s)
                .ok()
                .and_then(|v| v.get("model").and_then(Value::as_str).map(|n| n == model))
                .unwrap_or(false)
        })
        && let Ok(Value::Mapping(full)) = serde_yaml::to_value(sample)
    {
        m = full;
    }
    Some(m)
}

/// Deep merge: mappings merge key by key, anything else replaces. `comm` with another
/// `model` restarts from that model's defaults.
fn merge(base: &mut Value, overlay: Value, path: &str) {
    match overlay {
        Value::Mapping(over) if base.is_mapping() => {
            if path == "comm"
                && let Some(model) = over.get("model").and_then(Value::as_str)
                && base.get("model").and_then(Value::as_str) != Some(model)
            {
                let mut fresh = comm_defaults(model).unwrap_or_default();
                if comm_defaults(model).is_none() {
                    fresh.insert("model".into(), model.into());
                }
                *base = Value::Mapping(fresh);
            }
            let Value::Mapping(b) = base else { return };
            for (k, v) in over {
                let child = join(path, k.as_str().unwrap_or_default());
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v, &child),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        other => *base = other,
    }
}

/// The dotted paths of the non-mapping values in `v` (a section given as an empty mapping
/// counts as itself).
fn leaf_paths(v: &Value) -> Vec<String> {
    fn walk(v: &Value, prefix: &str, out: &mut Vec<String>) {
        match v {
            Value::Mapping(m) if !m.is_empty() => {
                for (k, v) in m {
                    walk(v, &join(prefix, k.as_str().unwrap_or_default()), out);
                }
            }
            _ if !prefix.is_empty() => out.push(prefix.to_string()),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(v, "", &mut out);
    out
}

fn lookup<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    if path.is_empty() {
        return Some(v);
    }
    path.split('.').try_fold(v, |v, seg| v.get(seg))
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() { key.to_string() } else { format!("{prefix}.{key}") }
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "nothing",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "text",
        Value::Sequence(_) => "a list",
        Value::Mapping(_) => "a mapping",
        Value::Tagged(_) => "a tagged value",
    }
}

/// `k` from "missing field `k`".
fn missing_field_name(problem: &str) -> Option<&str> {
    problem.strip_prefix("missing field `")?.split('`').next()
}

/// A serde_yaml error as a [`ConfigError`]: the path serde_yaml puts in front becomes the
/// field, its " at line L column C" tail becomes [`ConfigError::at`] (kept only when the
/// text is the user's, `located`).
fn from_serde(e: &serde_yaml::Error, located: bool) -> ConfigError {
    let mut text = e.to_string();
    let at = e.location().map(|l| (l.line(), l.column()));
    if let Some((line, column)) = at {
        let tail = format!(" at line {line} column {column}");
        if let Some(stripped) = text.strip_suffix(&tail) {
            text = stripped.to_string();
        }
    }
    let (field, problem) = match text.split_once(": ") {
        Some((p, rest))
            if !p.is_empty()
                && p.chars().all(|c| c.is_ascii_alphanumeric() || "_.[]".contains(c)) =>
        {
            (p.to_string(), rest.to_string())
        }
        _ => (String::new(), text),
    };
    ConfigError { field, problem: plain_types(&problem), at: if located { at } else { None } }
}

/// serde's Rust type names in words: "expected u64" becomes "expected a whole number".
fn plain_types(problem: &str) -> String {
    let mut out = problem.to_string();
    for (rust, words) in [
        ("u64", "a whole number (0 or more)"),
        ("usize", "a whole number (0 or more)"),
        ("u32", "a whole number (0 or more)"),
        ("f64", "a number"),
    ] {
        if let Some(head) = out.strip_suffix(&format!("expected {rust}")) {
            out = format!("{head}expected {words}");
        }
    }
    out
}

/// The path in `known` nearest to `path`: one with the same last segment if there is one
/// (a field given in the wrong section), else the most similar name (Jaro–Winkler, of the
/// last segment or the whole path), preferring paths in the same section; ties: the first.
fn nearest(path: &str, known: &[String]) -> Option<String> {
    let last = |p: &str| p.rsplit('.').next().unwrap_or(p).to_string();
    let parent = |p: &str| p.rsplit_once('.').map_or(String::new(), |(a, _)| a.to_string());
    if let Some(same) = known.iter().find(|k| last(k) == last(path)) {
        return Some(same.clone());
    }
    let mut best: Option<(f64, &String)> = None;
    for k in known {
        let score = strsim::jaro_winkler(&last(path), &last(k)).max(strsim::jaro_winkler(path, k))
            + if parent(k) == parent(path) { 0.05 } else { 0.0 };
        if best.is_none_or(|(b, _)| score > b) {
            best = Some((score, k));
        }
    }
    best.map(|(_, k)| k.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn maze_like() -> SimConfig {
        let mut c = SimConfig::default();
        c.windows.interval_steps = 450;
        c.windows.lookahead_steps = 68;
        c
    }

    #[test]
    fn an_overlay_keeps_the_fields_it_does_not_give() {
        let mut o = ConfigOverlay::new(&maze_like());
        let given = o.apply_yaml("team_size: 5\nwindows:\n  slack_steps: 30\n").unwrap();
        assert_eq!(given, ["team_size", "windows.slack_steps"]);
        let c = o.finish().unwrap();
        assert_eq!(c.team_size, 5);
        assert_eq!(c.windows.slack_steps, 30);
        assert_eq!(c.windows.interval_steps, 450, "the base's tuned value stays");
        assert_eq!(c.windows.lookahead_steps, 68);
        assert_eq!(o.layer_of("windows.slack_steps"), Some(0));
        assert_eq!(o.layer_of("windows.interval_steps"), None);
        // Empty or comment-only files change nothing.
        let mut o = ConfigOverlay::new(&maze_like());
        assert!(o.apply_yaml("# nothing\n").unwrap().is_empty());
        assert_eq!(o.finish().unwrap(), maze_like());
    }

    #[test]
    fn sets_apply_in_order_and_parse_yaml_scalars() {
        let mut o = ConfigOverlay::new(&maze_like());
        o.apply_yaml("team_size: 5\n").unwrap();
        assert_eq!(o.apply_set("team_size=7").unwrap(), "team_size");
        o.apply_set("multi_hop=false").unwrap();
        o.apply_set("exploration.region_weights.gain=0.75").unwrap();
        let c = o.finish().unwrap();
        assert_eq!(c.team_size, 7);
        assert!(!c.multi_hop);
        assert_eq!(c.exploration.region_weights.gain, 0.75);
        assert_eq!(o.layer_of("team_size"), Some(1));
        assert_eq!(o.layer_of("exploration.region_weights"), Some(3));
    }

    #[test]
    fn comm_merges_within_a_model_and_restarts_on_another() {
        let mut o = ConfigOverlay::new(&SimConfig::default());
        o.apply_set("comm.range_m=120").unwrap();
        assert_eq!(o.finish().unwrap().comm, CommModel::LineOfSight { range_m: 120.0 });
        // Switching to attenuation starts from its defaults.
        o.apply_set("comm.model=attenuation").unwrap();
        o.apply_set("comm.wall_loss_db=3").unwrap();
        let CommModel::Attenuation { wall_loss_db, range_m, .. } = o.finish().unwrap().comm else {
            panic!("not attenuation")
        };
        assert_eq!((wall_loss_db, range_m), (3.0, 1000.0));
        // Disk has no default range: it must be given.
        let mut o = ConfigOverlay::new(&SimConfig::default());
        o.apply_set("comm.model=disk").unwrap();
        let e = o.finish().unwrap_err();
        assert_eq!(e.field, "comm.range_m", "{e}");
        assert_eq!(o.layer_of(&e.field), Some(0));
        o.apply_set("comm.range_m=80").unwrap();
        assert_eq!(o.finish().unwrap().comm, CommModel::Disk { range_m: 80.0 });
        // A flow mapping sets the whole section at once.
        let mut o = ConfigOverlay::new(&SimConfig::default());
        o.apply_set("comm={model: disk, range_m: 50}").unwrap();
        assert_eq!(o.finish().unwrap().comm, CommModel::Disk { range_m: 50.0 });
        // A file with a partial comm section relies on the base's model.
        let mut o = ConfigOverlay::new(&SimConfig::default());
        o.apply_yaml("comm:\n  range_m: 90\n").unwrap();
        assert_eq!(o.finish().unwrap().comm, CommModel::LineOfSight { range_m: 90.0 });
    }

    #[test]
    fn unknown_paths_name_the_nearest_valid_one() {
        let mut o = ConfigOverlay::new(&SimConfig::default());
        let e = o.apply_set("windows.lookahed=5").unwrap_err();
        assert_eq!(e.field, "windows.lookahed");
        assert!(e.problem.contains("did you mean `windows.lookahead_steps`?"), "{e}");
        let e = o.apply_set("lookahead_steps=5").unwrap_err();
        assert!(e.problem.contains("`windows.lookahead_steps`"), "{e}");
        let e = o.apply_set("comm.wall_loss_db=5").unwrap_err();
        assert_eq!(e.field, "comm.wall_loss_db", "not a field of line_of_sight: {e}");
        let e = o.apply_set("team_size.x=5").unwrap_err();
        assert_eq!(e.field, "team_size", "{e}");
        let e = o.apply_set("team_size").unwrap_err();
        assert!(e.problem.contains("KEY.PATH=VALUE"), "{e}");
        let e = o.apply_set("windows..x=1").unwrap_err();
        assert!(e.problem.contains("empty segment"), "{e}");
        // Nothing of a failed layer was applied.
        assert_eq!(o.finish().unwrap(), SimConfig::default());
    }

    #[test]
    fn file_errors_name_the_field_and_the_place_once() {
        let mut o = ConfigOverlay::new(&SimConfig::default());
        let e = o.apply_yaml("team_size: 3\nlidar_rnage_m: 5\n").unwrap_err();
        assert_eq!(e.field, "lidar_rnage_m");
        assert_eq!(e.at, Some((2, 1)));
        assert_eq!(
            e.to_string(),
            "line 2, column 1: field `lidar_rnage_m`: unknown field; did you mean `lidar_range_m`?"
        );
        let e = o.apply_yaml("windows:\n  lookahed: 5\n").unwrap_err();
        assert_eq!((e.field.as_str(), e.at), ("windows.lookahed", Some((2, 3))), "{e}");
        let e = o.apply_yaml("windows:\n  interval_steps: abc\n").unwrap_err();
        assert_eq!(e.field, "windows.interval_steps");
        assert_eq!(e.at, Some((2, 19)));
        assert!(e.problem.starts_with("invalid type: string \"abc\""), "{e}");
        assert_eq!(e.to_string().matches("line").count(), 1, "{e}");
        let e = o.apply_yaml("team_size: [1\n").unwrap_err();
        assert!(e.at.is_some() && e.field.is_empty(), "{e}");
        let e = o.apply_yaml("- 1\n").unwrap_err();
        assert!(e.problem.contains("expected a mapping"), "{e}");
        let e = o.apply_yaml("comm:\n  model: disc\n  range_m: 3\n").unwrap_err();
        assert_eq!(e.field, "comm.model", "{e}");
    }

    #[test]
    fn validation_errors_come_from_the_merged_config() {
        let mut o = ConfigOverlay::new(&maze_like());
        o.apply_yaml("windows:\n  interval_steps: 50\n").unwrap();
        let e = o.finish().unwrap_err();
        assert_eq!(e.field, "windows.lookahead_steps", "68 > 50: {e}");
        assert_eq!(o.layer_of("windows.lookahead_steps"), None, "the base gave that one");
    }

    #[test]
    fn known_paths_follow_the_comm_model() {
        let mut o = ConfigOverlay::new(&SimConfig::default());
        let paths = o.known_paths();
        assert!(paths.contains(&"comm.range_m".to_string()));
        assert!(paths.contains(&"windows.graph_spacing_m".to_string()));
        assert!(!paths.contains(&"comm.exponent".to_string()));
        o.apply_set("comm.model=attenuation").unwrap();
        assert!(o.known_paths().contains(&"comm.exponent".to_string()));
    }
}
