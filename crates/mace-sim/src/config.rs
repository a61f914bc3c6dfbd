//! Simulation parameters: one plain struct per concern, every field documented with its unit
//! and default, unknown fields rejected by name (`deny_unknown_fields`), validated once so the
//! step loop cannot fail.
//!
//! A YAML config file holds a [`SimConfig`]; fields left out take their defaults. A map that
//! comes without a config gets [`SimConfig::scaled_for`]: the defaults are tuned for a
//! 250 m map and time- and length-like parameters scale with the map's diagonal, as the
//! paper scales `Δc`, `δ`, the weights and the clustering parameters per map.

use mace_core::comm::CommModel;
use mace_core::utility::{FrontierWeights, RegionWeights};
use serde::{Deserialize, Serialize};

mod overlay;
pub use overlay::ConfigOverlay;

/// Every parameter of a trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// Number of robots. Default 3.
    pub team_size: usize,
    /// LiDAR range, metres. Default 200 (the paper's).
    pub lidar_range_m: f64,
    /// Range of the information-gain ray cast that scores frontiers, metres. Default 60.
    /// The cost of one gain evaluation grows with its square; the term only ranks frontiers
    /// against each other, so a shorter range than the LiDAR keeps planning cheap. Set it to
    /// `lidar_range_m` for the literal definition.
    pub gain_range_m: f64,
    /// Information gains are ray-cast on blocks of cells this wide instead of the map's own
    /// cells (`mace_core::coarse_gain`): an approximation for fine maps, whose gain disc
    /// holds tens of thousands of cells. A block blocks sight when any of its cells is known
    /// occupied; the gain counts the unknown cells of the visible blocks. Metres, rounded to
    /// a whole number of cells (1 to 255); 0 (or anything up to one cell) means the map's
    /// cells (exact). Default 0; `scaled_for` sets it on maps finer than 1 m.
    pub gain_cell_m: f64,
    /// Communication model (`model: line_of_sight | disk | attenuation` plus its fields).
    /// Default line of sight with a 200 m range.
    pub comm: CommModel,
    /// Relay through teammates: a subteam is a connected component of the link graph.
    /// `false` exchanges only over direct links (Algorithm 1 as written). Default true.
    pub multi_hop: bool,
    /// Robot speed, metres per step. Default 1.
    pub speed_m_per_step: f64,
    /// Duration of one step, seconds (only for log timestamps). Default 1.
    pub step_duration_s: f64,
    /// Stop when shared coverage (explorable cells known free by every robot) reaches this
    /// fraction. Default 0.99.
    pub coverage_target: f64,
    /// Give up after this many steps; the trial is then marked unfinished. Default 20000.
    pub max_steps: u64,
    /// Run the map at this cell size instead of its own resolution, metres (`mace run
    /// --cell-size`): a coarse cell is blocked when any fine cell it covers is, so narrow
    /// passages can close (the run warns when the number of free areas changes). Must not be
    /// finer than the map. Default 0: the map's own resolution.
    pub cell_size_m: f64,
    /// Frontier extraction.
    pub frontier: FrontierConfig,
    /// Exploration regions and default exploration.
    pub exploration: ExplorationConfig,
    /// Communication windows (MACE) and meetings (Rendezvous).
    pub windows: WindowConfig,
    /// MACE's orienteering planner.
    pub vop: VopConfig,
    /// MACE variants (the `mace-*` strategies): every switch off by default, which is the
    /// paper's MACE.
    pub variants: VariantConfig,
}

/// How frontier cells are grouped into frontiers (SPEC §3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrontierConfig {
    /// Groups of fewer frontier cells are ignored (used only when no larger group is left).
    /// Default 4.
    pub min_cells: usize,
    /// Groups longer than this are split, metres. Default 20.
    pub max_extent_m: f64,
    /// A target whose cell stops being a frontier cell is moved to the nearest frontier cell
    /// within this distance of it (the frontier receded as it was approached); with none
    /// there, the target is dropped and the robot replans. Metres. Default 4.
    pub track_radius_m: f64,
    /// A dropped target (no progress possible) is not picked again for this many steps.
    /// Default 50.
    pub blacklist_steps: u64,
}

/// Default exploration: regions, utilities, re-auction triggers (SPEC §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExplorationConfig {
    /// Frontiers whose representatives lie within this distance form one region, metres.
    /// Default 40.
    pub region_radius_m: f64,
    /// `d_f`: a robot re-picks its region when no frontier lies within this distance of the
    /// region point, metres. Default 30.
    pub region_done_radius_m: f64,
    /// `Δm`: a subteam re-auctions regions (and MACE reschedules windows) when its fused map
    /// differs from the map at its last region update by more than this many cells.
    /// Default 400.
    pub map_change_cells: usize,
    /// A robot choosing a frontier searches its distance field only this far and treats
    /// frontiers and regions beyond it as unreachable, unless none lies within it (then the
    /// whole field). An approximation that makes a decision cost `O(radius²)` instead of
    /// `O(known map)`, for fine maps where robots decide nearly every step. Metres; 0 means
    /// no limit (exact). Default 0; `scaled_for` sets it on maps finer than 1 m.
    pub plan_radius_m: f64,
    /// Region utility weights `α_d, α_g, α_s`.
    pub region_weights: RegionWeights,
    /// Frontier utility weights `β_d, β_g, β_r, β_s`.
    pub frontier_weights: FrontierWeights,
}

/// Communication windows and meetings (SPEC §6, §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WindowConfig {
    /// `Δc`: steps from an encounter to the next communication window (MACE), and steps of
    /// exploration between whole-team meetings (Rendezvous). Default 367, fitted to the
    /// tuned shipped configs ([`FITTED_INTERVAL_FACTOR`] × [`REFERENCE_INTERVAL_STEPS`]).
    pub interval_steps: u64,
    /// `δ`: a MACE robot starts communication-aware planning this many steps before a
    /// window. Default 50, fitted to the tuned shipped configs
    /// ([`FITTED_LOOKAHEAD_SHARE`] of `interval_steps`).
    pub lookahead_steps: u64,
    /// `Δt_slack`: a corridor reachable within the budget plus this many steps is still
    /// pursued when no exploring route fits. Default 20.
    pub slack_steps: u64,
    /// How long a MACE robot waits at a communication point for its teammate, steps
    /// (∝ `Δt_slack`). Default 20.
    pub wait_steps: u64,
    /// Missed windows with a teammate before a mandatory rendezvous (a per-pair offset of
    /// 0, 1, 2, … is added so no robot owes two meetings at once). Default 4, the median of
    /// the tuned shipped configs.
    pub missed_limit: u32,
    /// How long robots wait at a mandatory rendezvous, steps. Default 80.
    pub forced_wait_steps: u64,
    /// How long a Rendezvous robot waits at the meeting point for the rest of the team
    /// after the meeting time, steps. Default 80.
    pub meeting_timeout_steps: u64,
    /// Graph lattice spacing for `G_move` / `G_comm`, metres. Default 5.
    pub graph_spacing_m: f64,
    /// At most this many cells are sampled along a corridor `C_ij`. Default 12.
    pub corridor_max_cells: usize,
}

/// The orienteering detour planner (SPEC §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VopConfig {
    /// Frontiers offered to the solver (the best by prize among those that fit the budget
    /// on their own). Default 25.
    pub max_frontiers: usize,
    /// Corridor cells tried as sinks (the nearest to the robot). Default 3.
    pub max_sinks: usize,
}

/// Where a pair's corridor is anchored when it is computed at an encounter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CorridorAnchor {
    /// Each robot's aggregate centroid of the regions `clusterAcrossTeam` gives it (the
    /// paper's Algorithm 3).
    Centroid,
    /// Each robot's claimed region point from the latest plans (where it is going to
    /// explore next), falling back to the centroid's fallback when it claims none.
    Region,
}

/// Mechanisms that change MACE (issue 12), each a switch that is off by default. Plain
/// `mace` reads the switches as given here (all off: the paper's MACE); each `mace-*`
/// strategy turns its own mechanism on whatever its switch says, and uses the parameters
/// given here (docs/strategies.md says what each changes and why).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VariantConfig {
    /// Corridor anchors (`mace-anchor`): `centroid` (the paper) or `region`. Default
    /// `centroid`.
    pub anchor: CorridorAnchor,
    /// Partner-aware pursuit (`mace-partner`): an unforced window is pursued only when the
    /// straight-line distance from the partner's last known plan (its frontier, else its
    /// region) to the corridor also fits the budget plus the slack. Default false.
    pub partner_aware: bool,
    /// Productive meeting points (`mace-frontier`): the corridor search adds a penalty to
    /// each end point for its path distance to the nearest fused frontier. Default false.
    pub frontier_preference: bool,
    /// Penalty per cell of distance from a corridor end point to the nearest frontier, in
    /// cells of path cost (dimensionless). Used when `frontier_preference` is on. Default
    /// 0.5.
    pub frontier_weight: f64,
    /// Cap on mandatory trips (`mace-cap`): a robot drops a mandatory rendezvous whose
    /// corridor is more than `cap_fraction · Δc` steps away; the window then passes as
    /// missed. Default false.
    pub cap_trips: bool,
    /// The cap as a fraction of `windows.interval_steps` (dimensionless, in (0, 1]). Used
    /// when `cap_trips` is on. Default 0.5.
    pub cap_fraction: f64,
    /// Value-weighed pursuit (`mace-value`): an unforced window is pursued only when the
    /// cells the meeting is expected to exchange (twice the cells the robot learned since
    /// it last talked to the partner that lie near the partner's plan) reach `value_ratio`
    /// times the cells both robots would learn in the steps of the trip and the wait.
    /// Default false.
    pub value_weighing: bool,
    /// The ratio of value to cost a window must reach (dimensionless, positive). Used when
    /// `value_weighing` is on. Default 1.
    pub value_ratio: f64,
}

impl Default for VariantConfig {
    fn default() -> Self {
        Self {
            anchor: CorridorAnchor::Centroid,
            partner_aware: false,
            frontier_preference: false,
            frontier_weight: 0.5,
            cap_trips: false,
            cap_fraction: 0.5,
            value_weighing: false,
            value_ratio: 1.0,
        }
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            team_size: 3,
            lidar_range_m: 200.0,
            gain_range_m: 60.0,
            gain_cell_m: 0.0,
            comm: CommModel::LineOfSight { range_m: 200.0 },
            multi_hop: true,
            speed_m_per_step: 1.0,
            step_duration_s: 1.0,
            coverage_target: 0.99,
            max_steps: 20_000,
            cell_size_m: 0.0,
            frontier: FrontierConfig::default(),
            exploration: ExplorationConfig::default(),
            windows: WindowConfig::default(),
            vop: VopConfig::default(),
            variants: VariantConfig::default(),
        }
    }
}

impl Default for FrontierConfig {
    fn default() -> Self {
        Self { min_cells: 4, max_extent_m: 20.0, track_radius_m: 4.0, blacklist_steps: 50 }
    }
}

impl Default for ExplorationConfig {
    fn default() -> Self {
        Self {
            region_radius_m: 40.0,
            region_done_radius_m: 30.0,
            map_change_cells: 400,
            plan_radius_m: 0.0,
            region_weights: RegionWeights::default(),
            frontier_weights: FrontierWeights::default(),
        }
    }
}

impl Default for WindowConfig {
    fn default() -> Self {
        Self {
            interval_steps: fitted_interval_steps(),
            lookahead_steps: fitted_lookahead_steps(),
            slack_steps: 20,
            wait_steps: 20,
            missed_limit: 4,
            forced_wait_steps: 80,
            meeting_timeout_steps: 80,
            graph_spacing_m: 5.0,
            corridor_max_cells: 12,
        }
    }
}

impl Default for VopConfig {
    fn default() -> Self {
        Self { max_frontiers: 25, max_sinks: 3 }
    }
}

/// A config value that cannot work, named by its YAML path: `line 2, column 3: field
/// `windows.lookahed`: unknown field; did you mean `windows.lookahead_steps`?`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.describe())]
pub struct ConfigError {
    /// Dotted path of the field, e.g. `windows.lookahead_steps`; empty for an error that
    /// belongs to no field (a YAML syntax error).
    pub field: String,
    /// What is wrong with it.
    pub problem: String,
    /// Line and column (1-based) in the YAML text, where the error was found in text the
    /// user wrote.
    pub at: Option<(usize, usize)>,
}

impl ConfigError {
    /// An error of `field` with no place in a file.
    pub fn new(field: &str, problem: impl Into<String>) -> Self {
        Self { field: field.to_string(), problem: problem.into(), at: None }
    }

    fn describe(&self) -> String {
        let at = self.at.map(|(l, c)| format!("line {l}, column {c}: ")).unwrap_or_default();
        if self.field.is_empty() {
            format!("{at}{}", self.problem)
        } else {
            format!("{at}field `{}`: {}", self.field, self.problem)
        }
    }
}

/// The size of the map the defaults are tuned for (the 250 m x 250 m maze), metres.
pub const REFERENCE_EXTENT_M: [f64; 2] = [250.0, 250.0];

/// On a map finer than 1 m, gains are cast on blocks of cells such that their range spans
/// about this many blocks (`gain_cell_m`, set by [`SimConfig::scaled_for`]): half the
/// reference's 60 cells of 1 m, so that a block stays well under a robot's gain range and
/// the disc holds about 2 800 blocks instead of tens of thousands of cells.
pub const GAIN_RANGE_BLOCKS: f64 = 30.0;

/// `Δc` on the reference map before the fit, steps: the base the tuning grids multiply
/// (`docs/tuning.md`: stage 1 tries 1, 2 and 3 times `k` × this on a map of scale `k`).
pub const REFERENCE_INTERVAL_STEPS: u64 = 150;

/// The default `Δc` as a multiple of `k` × [`REFERENCE_INTERVAL_STEPS`]: the geometric mean
/// of what `mace tune` chose on the four shipped maps (maze 450 = 3 × 150, tunnels 777 =
/// 3 × 259, tunnels_modified 518 = 2 × 259, urban 662 = 2 × 331), `√6 ≈ 2.449`. A map without a config
/// thus gets `Δc ≈ 1.04 ×` its diagonal crossing time (at 1 m per step). A test in `mace-cli`
/// recomputes it from the shipped configs.
pub const FITTED_INTERVAL_FACTOR: f64 = 2.449;

/// The default `δ` as a share of `Δc`: the geometric mean of the tuned shares (maze
/// 45/450 = 0.10, tunnels 117/777, tunnels_modified 78/518 and urban 99/662 = 0.15), 0.136.
pub const FITTED_LOOKAHEAD_SHARE: f64 = 0.136;

/// `Δc` on the reference map: [`FITTED_INTERVAL_FACTOR`] × [`REFERENCE_INTERVAL_STEPS`].
const fn fitted_interval_steps() -> u64 {
    // 2.449 × 150 = 367.35; `f64::round` is not const.
    (FITTED_INTERVAL_FACTOR * REFERENCE_INTERVAL_STEPS as f64 + 0.5) as u64
}

/// `δ` on the reference map: [`FITTED_LOOKAHEAD_SHARE`] of [`fitted_interval_steps`].
const fn fitted_lookahead_steps() -> u64 {
    (FITTED_LOOKAHEAD_SHARE * fitted_interval_steps() as f64 + 0.5) as u64
}

/// `k`: the diagonal of a map of `extent_m` against the reference's, clamped to 0.2–10, the
/// factor [`SimConfig::scaled_for`] multiplies times by.
pub fn map_scale(extent_m: [f64; 2]) -> f64 {
    let reference = REFERENCE_EXTENT_M[0].hypot(REFERENCE_EXTENT_M[1]);
    (extent_m[0].hypot(extent_m[1]) / reference).clamp(0.2, 10.0)
}

impl SimConfig {
    /// Parses a YAML config; fields left out take their defaults. Unknown fields are
    /// rejected with their path, the nearest valid name, and the line and column.
    pub fn from_yaml(text: &str) -> Result<Self, ConfigError> {
        SimConfig::default().overlaid_with(text)
    }

    /// This config with the fields `text` (YAML) gives replaced; see [`ConfigOverlay`].
    ///
    /// # Errors
    /// As [`ConfigOverlay::apply_yaml`] and [`ConfigOverlay::finish`].
    pub fn overlaid_with(&self, text: &str) -> Result<Self, ConfigError> {
        let mut overlay = ConfigOverlay::new(self);
        overlay.apply_yaml(text)?;
        overlay.finish()
    }

    /// The config as YAML (every field, resolved).
    pub fn to_yaml(&self) -> String {
        serde_yaml::to_string(self).unwrap_or_default()
    }

    /// Defaults scaled to a map of `extent_m = [width, height]` metres at `resolution_m`
    /// metres per cell.
    ///
    /// By extent, as the paper adjusts them per map: times (`Δc`, `δ`, slack, waits) and the
    /// region radii grow with the map diagonal relative to the 250 m reference, by `k`
    /// (clamped to 0.2–10), and `Δm` with `k²`.
    ///
    /// By resolution, for the values that on the 1 m reference are really cell counts: on a
    /// map finer than 1 m, the frontier's minimum size and maximum extent, the target
    /// tracking radius, the gain range and the graph spacing keep their share of a map
    /// smaller than the reference (they are multiplied by the diagonal ratio, unclamped, at
    /// most 1) but never fall below their reference count of cells; `Δm`, an area, is
    /// converted from square metres to cells. Finer than 1 m, `exploration.plan_radius_m` becomes `region_done_radius_m` (an
    /// approximation: see the field). On a 1 m map every one of these stays the reference
    /// value, so maps at 1 m get what they got before.
    pub fn scaled_for(extent_m: [f64; 2], resolution_m: f64) -> Self {
        let reference = REFERENCE_EXTENT_M[0].hypot(REFERENCE_EXTENT_M[1]);
        let share = extent_m[0].hypot(extent_m[1]) / reference;
        let k = map_scale(extent_m);
        let r = if resolution_m.is_finite() && resolution_m > 0.0 { resolution_m } else { 1.0 };
        let mut c = SimConfig::default();
        let steps = |v: u64| ((v as f64) * k).round().max(1.0) as u64;
        c.windows.interval_steps = steps(c.windows.interval_steps);
        c.windows.lookahead_steps = steps(c.windows.lookahead_steps);
        c.windows.slack_steps = steps(c.windows.slack_steps);
        c.windows.wait_steps = steps(c.windows.wait_steps);
        c.windows.forced_wait_steps = steps(c.windows.forced_wait_steps);
        c.windows.meeting_timeout_steps = steps(c.windows.meeting_timeout_steps);
        c.exploration.region_radius_m *= k;
        c.exploration.region_done_radius_m *= k;
        // Δm: 400 cells of 1 m on the reference, an area: k² of it in square metres, then
        // in cells of this map.
        c.exploration.map_change_cells =
            ((c.exploration.map_change_cells as f64) * k * k / (r * r)).round().max(1.0) as usize;
        c.max_steps = steps(c.max_steps).max(1000);
        // Lengths that are cell counts on the reference: their share of a smaller map, and
        // at least the reference's number of cells.
        let small = if share.is_finite() { share.min(1.0) } else { 1.0 };
        // Rounded to whole cells of this map (at 1 m: the reference's whole numbers).
        let cells = |len_m: f64| ((len_m * small).max(len_m * r.min(1.0)) / r).round() * r;
        c.frontier.max_extent_m = cells(c.frontier.max_extent_m);
        c.frontier.track_radius_m = cells(c.frontier.track_radius_m);
        c.gain_range_m = cells(c.gain_range_m);
        c.windows.graph_spacing_m = cells(c.windows.graph_spacing_m);
        // Finer than 1 m, a robot moving 1 m per step reaches its target nearly every step:
        // decisions search the distance field only as far as `d_f`.
        // and gains are cast on blocks of cells, so that their range spans about
        // `GAIN_RANGE_BLOCKS` blocks (a few thousand in the disc, not tens of thousands).
        if r < 1.0 {
            c.exploration.plan_radius_m = c.exploration.region_done_radius_m;
            let factor = (c.gain_range_m / r / GAIN_RANGE_BLOCKS).round();
            if factor > 1.0 {
                c.gain_cell_m = factor.min(f64::from(mace_core::coarse_gain::MAX_FACTOR)) * r;
            }
        }
        let min_len_m = cells(c.frontier.min_cells as f64);
        c.frontier.min_cells = ((min_len_m / r).round() as usize).max(c.frontier.min_cells);
        c
    }

    /// Checks every field once; the simulation relies on this.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let err = |field: &str, problem: String| Err(ConfigError::new(field, problem));
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                err(field, format!("must be a positive number, got {v}"))
            }
        };
        let nonneg = |field: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                err(field, format!("must be zero or positive, got {v}"))
            }
        };
        if !(1..=64).contains(&self.team_size) {
            return err("team_size", format!("must be between 1 and 64, got {}", self.team_size));
        }
        pos("lidar_range_m", self.lidar_range_m)?;
        pos("gain_range_m", self.gain_range_m)?;
        nonneg("gain_cell_m", self.gain_cell_m)?;
        self.comm.validate().map_err(|p| {
            // The model names the field first (`range_m must be positive, got -5`).
            match p.split_once(' ') {
                Some((name, rest)) if name.chars().all(|c| c.is_ascii_lowercase() || c == '_') => {
                    ConfigError::new(&format!("comm.{name}"), rest)
                }
                _ => ConfigError::new("comm", p),
            }
        })?;
        pos("speed_m_per_step", self.speed_m_per_step)?;
        pos("step_duration_s", self.step_duration_s)?;
        if !(self.coverage_target > 0.0 && self.coverage_target <= 1.0) {
            return err(
                "coverage_target",
                format!("must be in (0, 1], got {}", self.coverage_target),
            );
        }
        if self.max_steps == 0 {
            return err("max_steps", "must be at least 1".into());
        }
        nonneg("cell_size_m", self.cell_size_m)?;
        pos("frontier.max_extent_m", self.frontier.max_extent_m)?;
        nonneg("frontier.track_radius_m", self.frontier.track_radius_m)?;
        pos("exploration.region_radius_m", self.exploration.region_radius_m)?;
        nonneg("exploration.region_done_radius_m", self.exploration.region_done_radius_m)?;
        nonneg("exploration.plan_radius_m", self.exploration.plan_radius_m)?;
        let rw = &self.exploration.region_weights;
        for (f, v) in [("distance", rw.distance), ("gain", rw.gain), ("spread", rw.spread)] {
            nonneg(&format!("exploration.region_weights.{f}"), v)?;
        }
        let fw = &self.exploration.frontier_weights;
        for (f, v) in [
            ("distance", fw.distance),
            ("gain", fw.gain),
            ("alignment", fw.alignment),
            ("spread", fw.spread),
        ] {
            nonneg(&format!("exploration.frontier_weights.{f}"), v)?;
        }
        if self.windows.interval_steps == 0 {
            return err("windows.interval_steps", "must be at least 1".into());
        }
        if self.windows.lookahead_steps > self.windows.interval_steps {
            return err(
                "windows.lookahead_steps",
                format!("must not exceed windows.interval_steps ({})", self.windows.interval_steps),
            );
        }
        pos("windows.graph_spacing_m", self.windows.graph_spacing_m)?;
        if self.windows.corridor_max_cells < 2 {
            return err("windows.corridor_max_cells", "must be at least 2".into());
        }
        if !(self.variants.frontier_weight.is_finite() && self.variants.frontier_weight >= 0.0) {
            return err("variants.frontier_weight", "must be a finite number ≥ 0".into());
        }
        if !(self.variants.cap_fraction > 0.0 && self.variants.cap_fraction <= 1.0) {
            return err("variants.cap_fraction", "must be in (0, 1]".into());
        }
        pos("variants.value_ratio", self.variants.value_ratio)?;
        if self.vop.max_sinks == 0 {
            return err("vop.max_sinks", "must be at least 1".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip_through_yaml() {
        let c = SimConfig::default();
        assert_eq!(SimConfig::from_yaml(&c.to_yaml()).unwrap(), c);
        let partial =
            SimConfig::from_yaml("team_size: 5\nwindows:\n  interval_steps: 300\n").unwrap();
        assert_eq!(partial.team_size, 5);
        assert_eq!(partial.windows.interval_steps, 300);
        assert_eq!(partial.windows.lookahead_steps, 50);
    }

    #[test]
    fn unknown_fields_are_named() {
        let e = SimConfig::from_yaml("team_size: 3\nlidar_rnage_m: 5\n").unwrap_err();
        assert!(e.to_string().contains("lidar_rnage_m"), "{e}");
        assert!(e.to_string().contains("line 2"), "{e}");
        let e = SimConfig::from_yaml("windows:\n  lookahed: 5\n").unwrap_err();
        assert!(e.to_string().contains("lookahed"), "{e}");
    }

    #[test]
    fn bad_values_are_named() {
        let e = SimConfig::from_yaml("windows:\n  interval_steps: 10\n  lookahead_steps: 20\n")
            .unwrap_err();
        assert_eq!(e.field, "windows.lookahead_steps");
        let e = SimConfig::from_yaml("comm:\n  model: disk\n  range_m: -3\n").unwrap_err();
        assert_eq!(e.field, "comm.range_m");
        assert_eq!(e.problem, "must be positive, got -3");
        let e = SimConfig::from_yaml("coverage_target: 1.5\n").unwrap_err();
        assert_eq!(e.field, "coverage_target");
    }

    /// `docs/config.md` documents every field a config can hold.
    #[test]
    fn every_field_is_documented() {
        let doc = include_str!("../../../docs/config.md");
        let value: serde_yaml::Value =
            serde_yaml::from_str(&SimConfig::default().to_yaml()).unwrap();
        fn keys(v: &serde_yaml::Value, prefix: &str, out: &mut Vec<String>) {
            if let serde_yaml::Value::Mapping(m) = v {
                for (k, v) in m {
                    let k = k.as_str().unwrap_or_default();
                    let path =
                        if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
                    out.push(path.clone());
                    keys(v, &path, out);
                }
            }
        }
        let mut all = Vec::new();
        keys(&value, "", &mut all);
        for path in all {
            let leaf = path.rsplit('.').next().unwrap();
            let section = path.split('.').next().unwrap();
            assert!(
                doc.contains(&format!("`{path}"))
                    || (doc.contains(&format!("`{section}")) && doc.contains(leaf)),
                "docs/config.md does not document `{path}`"
            );
        }
    }

    #[test]
    fn scaling_follows_the_diagonal() {
        let c = SimConfig::scaled_for([500.0, 500.0], 1.0);
        let k = 500f64.hypot(500.0) / 250f64.hypot(250.0);
        assert_eq!(c.windows.interval_steps, (367.0 * k).round() as u64);
        assert_eq!(c.windows.lookahead_steps, (50.0 * k).round() as u64);
        assert!((c.exploration.region_radius_m - 40.0 * k).abs() < 1e-9);
        assert!(c.validate().is_ok());
        assert_eq!(SimConfig::scaled_for([250.0, 250.0], 1.0), SimConfig::default());
    }

    /// At 1 m the cell-count values stay the reference's, whatever the size (a 64 x 64
    /// MovingAI room); on a 0.05 m ROS map and a 0.1 m office they keep a share of the map
    /// in metres and at least the reference's cells, and `Δm` is the same area.
    #[test]
    fn scaling_follows_the_resolution() {
        let d = SimConfig::default();
        let room = SimConfig::scaled_for([64.0, 64.0], 1.0);
        assert_eq!(room.frontier, d.frontier);
        assert_eq!((room.gain_range_m, room.windows.graph_spacing_m), (60.0, 5.0));
        assert!((room.exploration.region_radius_m - 40.0 * 64.0 / 250.0).abs() < 1e-9);
        assert!(room.validate().is_ok());

        // depot: 604 x 307 cells of 0.05 m; the diagonal ratio is 0.0958 (k, for times, is
        // clamped to 0.2).
        let depot = SimConfig::scaled_for([30.2, 15.35], 0.05);
        let share = 30.2f64.hypot(15.35) / 250f64.hypot(250.0);
        let whole = |m: f64| (m / 0.05).round() * 0.05;
        assert!((depot.gain_range_m - whole(60.0 * share)).abs() < 1e-9, "{}", depot.gain_range_m);
        assert!((depot.gain_range_m - 5.75).abs() < 1e-9);
        assert!((depot.windows.graph_spacing_m - 0.5).abs() < 1e-9);
        assert!((depot.frontier.max_extent_m - whole(20.0 * share)).abs() < 1e-9);
        assert!((depot.frontier.track_radius_m - 0.4).abs() < 1e-9);
        assert_eq!(depot.frontier.min_cells, 8);
        // 400 cells x 0.2² = 16 m², in 0.05 m cells.
        assert_eq!(depot.exploration.map_change_cells, 6400);
        // Δc: 367 × 0.2 (clamped).
        assert_eq!(depot.windows.interval_steps, 73);
        assert!((depot.exploration.plan_radius_m - 6.0).abs() < 1e-9);
        assert_eq!(room.exploration.plan_radius_m, 0.0);
        // Gains on blocks: 115 cells of range / 30 blocks, rounded: 4 cells, 0.2 m.
        assert!((depot.gain_cell_m - 0.2).abs() < 1e-9, "{}", depot.gain_cell_m);
        assert_eq!(room.gain_cell_m, 0.0);
        assert!(depot.validate().is_ok());

        // A 0.1 m office of 540 x 587 cells.
        let office = SimConfig::scaled_for([54.0, 58.7], 0.1);
        let k = 54f64.hypot(58.7) / 250f64.hypot(250.0);
        assert!((office.gain_range_m - (600.0 * k).round() / 10.0).abs() < 1e-9);
        assert_eq!(office.frontier.min_cells, (4.0 * k / 0.1).round() as usize);
        assert_eq!(office.exploration.map_change_cells, (400.0 * k * k / 0.01).round() as usize);
        let blocks = (office.gain_range_m / 0.1 / GAIN_RANGE_BLOCKS).round();
        assert!((office.gain_cell_m - blocks * 0.1).abs() < 1e-9, "{}", office.gain_cell_m);
        assert!(office.validate().is_ok());

        // Very fine: never fewer cells than the reference.
        let tiny = SimConfig::scaled_for([2.0, 2.0], 0.01);
        assert!(tiny.gain_range_m >= 60.0 * 0.01 - 1e-12);
        assert!(tiny.frontier.min_cells >= 4);
    }
}
