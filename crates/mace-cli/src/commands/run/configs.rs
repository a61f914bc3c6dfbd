//! Which [`SimConfig`] a map of `mace run` gets: `--config FILE` when given, else the
//! shipped map's own `configs/<name>.yaml` (embedded in the binary, like the maps, so a fresh
//! clone or an installed binary needs no file), else the defaults scaled to the map's extent.
//! This module reads only the `--config` file; it decides nothing about maps.

use crate::error::BadInputExt as _;
use crate::mapload::{LoadedMap, MapSource};
use anyhow::Context as _;
use mace_sim::SimConfig;
use std::path::Path;

/// The per-map configs of the shipped maps, `(map name, YAML text)`, embedded from
/// `configs/`. Every entry of [`crate::shipped::SHIPPED`] has one (a test checks).
const SHIPPED_CONFIGS: &[(&str, &str)] = &[
    ("maze", include_str!("../../../../../configs/maze.yaml")),
    ("tunnels", include_str!("../../../../../configs/tunnels.yaml")),
    ("tunnels_modified", include_str!("../../../../../configs/tunnels_modified.yaml")),
    ("urban", include_str!("../../../../../configs/urban.yaml")),
];

/// A resolved config and a phrase saying where it came from (recorded in `run.yaml`).
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedConfig {
    /// The parameters.
    pub config: SimConfig,
    /// E.g. `--config my.yaml`, `shipped configs/maze.yaml`, `scaled_for(40 x 30 m)`.
    pub source: String,
}

/// Reads and validates a `--config` file.
///
/// # Errors
/// Bad input naming the file: unreadable, malformed YAML or an unknown field (with serde's
/// line and column and the field's name), or a value out of range (with its dotted path).
pub fn read_config_file(path: &Path) -> anyhow::Result<ResolvedConfig> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).bad_input(|| format!("{shown}: cannot read"))?;
    let config = SimConfig::from_yaml(&text).bad_input(|| shown.to_string())?;
    Ok(ResolvedConfig { config, source: format!("--config {shown}") })
}

/// The config of `map` when no `--config` was given.
///
/// # Errors
/// Internal failure if an embedded config does not parse (the tests rule that out).
pub fn default_for(map: &LoadedMap) -> anyhow::Result<ResolvedConfig> {
    if matches!(map.source, MapSource::Shipped)
        && let Some((name, text)) = SHIPPED_CONFIGS.iter().find(|(n, _)| *n == map.name)
    {
        let config = SimConfig::from_yaml(text)
            .with_context(|| format!("embedded configs/{name}.yaml is invalid"))?;
        return Ok(ResolvedConfig { config, source: format!("shipped configs/{name}.yaml") });
    }
    let [w_m, h_m] = map.truth.geometry().extent_m();
    Ok(ResolvedConfig {
        config: SimConfig::scaled_for([w_m, h_m]),
        source: format!("scaled_for({w_m} x {h_m} m)"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shipped::SHIPPED;

    #[test]
    fn every_shipped_map_has_a_valid_embedded_config() {
        assert_eq!(SHIPPED_CONFIGS.len(), SHIPPED.len());
        for m in SHIPPED {
            let loaded = crate::mapload::load(m.name).unwrap();
            let resolved = default_for(&loaded).unwrap();
            assert_eq!(resolved.source, format!("shipped configs/{}.yaml", m.name));
        }
    }

    #[test]
    fn a_map_file_gets_the_scaled_defaults() {
        let truth = mace_core::formats::ascii::parse("....\n....\n").unwrap().truth;
        let map = LoadedMap {
            name: "tiny".into(),
            truth,
            source: MapSource::MovingAi { path: "tiny.map".into() },
        };
        let resolved = default_for(&map).unwrap();
        assert_eq!(resolved.config, SimConfig::scaled_for([4.0, 2.0]));
        assert_eq!(resolved.source, "scaled_for(4 x 2 m)");
    }
}
