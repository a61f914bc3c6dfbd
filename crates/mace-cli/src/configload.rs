//! Which [`SimConfig`] a map runs with: a `--config` file if given, else the shipped map's
//! own `configs/<name>.yaml` (embedded in the binary), else the defaults scaled to the map's
//! size.

use crate::error::{BadInputExt, bad_input};
use crate::mapload::{LoadedMap, MapSource};
use mace_sim::SimConfig;
use std::path::Path;

/// The configs of the shipped maps, embedded so `mace run --map maze` works anywhere.
pub const SHIPPED_CONFIGS: &[(&str, &str)] = &[
    ("maze", include_str!("../../../configs/maze.yaml")),
    ("tunnels", include_str!("../../../configs/tunnels.yaml")),
    ("tunnels_modified", include_str!("../../../configs/tunnels_modified.yaml")),
    ("urban", include_str!("../../../configs/urban.yaml")),
];

/// A resolved config and where it came from.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The parameters.
    pub config: SimConfig,
    /// "configs/maze.yaml (embedded)", a file path, or "defaults scaled to the map size".
    pub source: String,
}

/// Resolves the config of `map`.
///
/// # Errors
/// Bad input when the file cannot be read or is not a valid config (the message names the
/// file, the line and the field).
pub fn resolve(map: &LoadedMap, file: Option<&Path>) -> anyhow::Result<Resolved> {
    if let Some(path) = file {
        let text = std::fs::read_to_string(path)
            .bad_input(|| format!("{}: cannot read", path.display()))?;
        let config = SimConfig::from_yaml(&text)
            .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        return Ok(Resolved { config, source: path.display().to_string() });
    }
    if matches!(map.source, MapSource::Shipped)
        && let Some((name, text)) = SHIPPED_CONFIGS.iter().find(|(n, _)| *n == map.name)
    {
        let config = SimConfig::from_yaml(text)
            .map_err(|e| bad_input(format!("configs/{name}.yaml (embedded): {e}")))?;
        return Ok(Resolved { config, source: format!("configs/{name}.yaml (embedded)") });
    }
    Ok(Resolved {
        config: SimConfig::scaled_for(map.truth.geometry().extent_m()),
        source: "defaults scaled to the map size".to_string(),
    })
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
}
