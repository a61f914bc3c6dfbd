//! A [`SimConfig`] converted once into the units the step loop works in (cells and cells per
//! step), so no conversion happens in the inner loop.

use crate::config::SimConfig;
use mace_core::frontier::FrontierParams;
use mace_core::grid::GridGeometry;

/// Derived, validated parameters of a trial.
#[derive(Debug, Clone)]
pub(crate) struct Params<'a> {
    pub cfg: &'a SimConfig,
    pub res_m: f64,
    pub lidar_cells: f64,
    pub gain_cells: f64,
    /// `gain_cell_m` in cells of the map: the side of the blocks gains are cast on (1: the
    /// map's cells, exact).
    pub gain_factor: u32,
    /// Distance a robot may move per step, cells.
    pub speed_cells: f64,
    pub frontier: FrontierParams,
    pub track_radius_cells: i32,
    pub region_radius_cells: f64,
    pub region_done_cells: f64,
    pub spacing_cells: u32,
    /// `exploration.plan_radius_m` in cells; `None` for no limit.
    pub plan_radius_cells: Option<f64>,
}

impl<'a> Params<'a> {
    pub fn new(cfg: &'a SimConfig, geom: &GridGeometry) -> Self {
        let res = geom.resolution_m();
        Self {
            cfg,
            res_m: res,
            lidar_cells: cfg.lidar_range_m / res,
            gain_cells: cfg.gain_range_m / res,
            gain_factor: (cfg.gain_cell_m / res)
                .round()
                .clamp(1.0, f64::from(mace_core::coarse_gain::MAX_FACTOR))
                as u32,
            speed_cells: cfg.speed_m_per_step / res,
            frontier: FrontierParams {
                min_cells: cfg.frontier.min_cells.max(1),
                max_extent_cells: cfg.frontier.max_extent_m / res,
            },
            track_radius_cells: (cfg.frontier.track_radius_m / res).round() as i32,
            region_radius_cells: cfg.exploration.region_radius_m / res,
            region_done_cells: cfg.exploration.region_done_radius_m / res,
            spacing_cells: ((cfg.windows.graph_spacing_m / res).round() as u32).max(1),
            plan_radius_cells: (cfg.exploration.plan_radius_m > 0.0)
                .then(|| cfg.exploration.plan_radius_m / res),
        }
    }

    /// Steps needed to drive `cells`.
    pub fn steps_for(&self, cells: f64) -> f64 {
        cells / self.speed_cells
    }
}
