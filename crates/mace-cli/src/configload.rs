//! Which [`SimConfig`] a map runs with: the map's own config — the shipped map's
//! `configs/<name>.yaml` (embedded in the binary), else the defaults scaled to the map's
//! size — with the `--config` file and each `--set KEY.PATH=VALUE` laid over it, in that
//! order. A layer's fields win; every other field keeps the value below it
//! ([`mace_sim::config::ConfigOverlay`]).

use crate::error::{BadInputExt, bad_input};
use crate::mapload::LoadedMap;
use mace_sim::SimConfig;
use mace_sim::config::ConfigOverlay;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The configs of the shipped maps, embedded so `mace run --map maze` works anywhere.
pub const SHIPPED_CONFIGS: &[(&str, &str)] = &[
    ("maze", include_str!("../../../configs/maze.yaml")),
    ("tunnels", include_str!("../../../configs/tunnels.yaml")),
    ("tunnels_modified", include_str!("../../../configs/tunnels_modified.yaml")),
    ("urban", include_str!("../../../configs/urban.yaml")),
];

/// `--config FILE` and `--set KEY.PATH=VALUE` as given on the command line: layers on top of
/// a map's own config, applied in that order (the file, then each `--set`).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Overrides {
    /// The `--config` file.
    pub file: Option<PathBuf>,
    /// The `--set` assignments, in command-line order.
    pub sets: Vec<String>,
}

impl Overrides {
    /// Only a file (what `mace experiment` and older callers pass).
    pub fn file(file: Option<&Path>) -> Self {
        Self { file: file.map(Path::to_path_buf), sets: Vec::new() }
    }

    /// Whether there is nothing to lay over the map's own config.
    pub fn is_empty(&self) -> bool {
        self.file.is_none() && self.sets.is_empty()
    }
}

/// One layer of a resolved config, as `run.yaml` records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigLayer {
    /// `configs/maze.yaml (embedded)`, `defaults scaled to the map size`, a file path, or
    /// `--set KEY=VALUE`.
    pub source: String,
    /// The fields this layer gave (dotted paths); empty for the base, which gives all.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fields: Vec<String>,
}

/// A resolved config and where it came from.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The parameters.
    pub config: SimConfig,
    /// The layers joined by ` + `, e.g. `configs/maze.yaml (embedded) + c.yaml`.
    pub source: String,
    /// The base first, then each overlay.
    pub layers: Vec<ConfigLayer>,
}

/// Resolves the config of `map` with at most a `--config` file.
///
/// # Errors
/// As [`resolve_with`].
pub fn resolve(map: &LoadedMap, file: Option<&Path>) -> anyhow::Result<Resolved> {
    resolve_with(map, &Overrides::file(file))
}

/// Resolves the config of `map`: its own (the shipped map's `configs/<name>.yaml`, else the
/// defaults scaled to its size), then the `--config` file and each `--set` laid over it;
/// the fields a layer gives win.
///
/// # Errors
/// Bad input when the file cannot be read, or a layer or the merged config is not valid
/// (the message names the layer, the field and, inside a file, the line).
pub fn resolve_with(map: &LoadedMap, overrides: &Overrides) -> anyhow::Result<Resolved> {
    let (base, base_source) = base_config(map)?;
    let mut overlay = ConfigOverlay::new(&base);
    let mut layers = vec![ConfigLayer { source: base_source, fields: Vec::new() }];
    if let Some(path) = &overrides.file {
        let text = std::fs::read_to_string(path)
            .bad_input(|| format!("{}: cannot read", path.display()))?;
        let fields =
            overlay.apply_yaml(&text).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        layers.push(ConfigLayer { source: path.display().to_string(), fields });
    }
    for set in &overrides.sets {
        let field = overlay.apply_set(set).map_err(|e| bad_input(format!("--set {set}: {e}")))?;
        layers.push(ConfigLayer { source: format!("--set {set}"), fields: vec![field] });
    }
    let config = overlay.finish().map_err(|e| {
        // The layer that gave the field at fault (the base when no overlay touched it).
        let layer = overlay.layer_of(&e.field).map_or(0, |k| k + 1);
        let what = if layer == 0 {
            layers.iter().map(|l| l.source.as_str()).collect::<Vec<_>>().join(" + ")
        } else {
            layers[layer].source.clone()
        };
        bad_input(format!("map `{}`: {what}: {e}", map.name))
    })?;
    let source = layers.iter().map(|l| l.source.as_str()).collect::<Vec<_>>().join(" + ");
    Ok(Resolved { config, source, layers })
}

/// The map's own config and its description.
fn base_config(map: &LoadedMap) -> anyhow::Result<(SimConfig, String)> {
    if map.source.is_shipped()
        && let Some((name, text)) = SHIPPED_CONFIGS.iter().find(|(n, _)| *n == map.name)
    {
        let source = format!("configs/{name}.yaml (embedded)");
        let config = SimConfig::from_yaml(text).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
        return Ok((config, source));
    }
    Ok((
        SimConfig::scaled_for(map.truth.geometry().extent_m(), map.truth.geometry().resolution_m()),
        "defaults scaled to the map size".to_string(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_map_has_a_valid_config() {
        for m in crate::shipped::SHIPPED {
            let (_, text) = SHIPPED_CONFIGS
                .iter()
                .find(|(n, _)| *n == m.name)
                .expect("config for every shipped map");
            SimConfig::from_yaml(text).unwrap_or_else(|e| panic!("configs/{}.yaml: {e}", m.name));
        }
        assert_eq!(SHIPPED_CONFIGS.len(), crate::shipped::SHIPPED.len());
    }

    /// The window defaults of a map without a config carry the tuning: `Δc` is the
    /// geometric mean over the shipped maps of the tuned `Δc` as a multiple of `k` × 150
    /// (`k` the map's scale), `δ` the geometric mean of the tuned `δ / Δc`, and
    /// `missed_limit` the median. Retuning a shipped config without refitting fails here.
    #[test]
    fn window_defaults_are_the_fit_to_the_tuned_configs() {
        use mace_sim::config::{
            FITTED_INTERVAL_FACTOR, FITTED_LOOKAHEAD_SHARE, REFERENCE_INTERVAL_STEPS, map_scale,
        };
        let (mut factors, mut shares, mut limits) = (Vec::new(), Vec::new(), Vec::new());
        for m in crate::shipped::SHIPPED {
            let geometry = *m.parse().unwrap().geometry();
            let k = map_scale(geometry.extent_m());
            let (_, text) = SHIPPED_CONFIGS.iter().find(|(n, _)| *n == m.name).unwrap();
            let w = SimConfig::from_yaml(text).unwrap().windows;
            let scaled = (REFERENCE_INTERVAL_STEPS as f64 * k).round();
            factors.push(w.interval_steps as f64 / scaled);
            shares.push(w.lookahead_steps as f64 / w.interval_steps as f64);
            limits.push(w.missed_limit);
        }
        let geomean = |v: &[f64]| (v.iter().map(|x| x.ln()).sum::<f64>() / v.len() as f64).exp();
        assert!((geomean(&factors) - FITTED_INTERVAL_FACTOR).abs() < 0.005, "{factors:?}");
        assert!((geomean(&shares) - FITTED_LOOKAHEAD_SHARE).abs() < 0.005, "{shares:?}");
        limits.sort_unstable();
        let median = (limits[(limits.len() - 1) / 2] + limits[limits.len() / 2]) / 2;
        let d = SimConfig::default().windows;
        assert_eq!(d.missed_limit, median, "{limits:?}");
        let interval = (FITTED_INTERVAL_FACTOR * REFERENCE_INTERVAL_STEPS as f64).round() as u64;
        assert_eq!(d.interval_steps, interval);
        assert_eq!(d.lookahead_steps, (FITTED_LOOKAHEAD_SHARE * interval as f64).round() as u64);
    }
}
