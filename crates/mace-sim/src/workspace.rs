//! Scratch buffers of a trial, reused by every robot and every step so planning allocates
//! nothing once the buffers have grown (rapier keeps its solver scratch the same way).
//! Nothing here is state: any field may be overwritten by the next planning call.

use mace_core::corridor::CorridorScratch;
use mace_core::distance_field::DistanceField;
use mace_core::frontier::{Frontier, FrontierScratch};
use mace_core::grid::{Cell, GridGeometry};
use mace_core::orienteering::VopWorkspace;
use mace_core::paths::PathScratch;
use mace_core::regions::Region;
use mace_core::visibility::FovScratch;

/// A robot's state as far as its distance field depends on it: the field over its believed
/// free cells from its cell. The belief changes only by appending to the robot's journal, so
/// the journal length stands for the belief.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldKey {
    /// The robot.
    pub robot: usize,
    /// Its cell.
    pub pos: Cell,
    /// Its journal length.
    pub journal_len: usize,
}

impl FieldKey {
    /// The key of `robot`'s current state.
    pub fn of(robot: &crate::robot::Robot) -> Self {
        Self { robot: robot.id, pos: robot.pos, journal_len: robot.journal.len() }
    }
}

/// Reusable buffers for one trial.
#[derive(Debug)]
pub struct Workspace {
    /// Shadowcasting buffers (sensing, gains).
    pub fov: FovScratch,
    /// Distance field from the planning robot.
    pub robot_field: DistanceField,
    /// The robot state `robot_field` was computed for, when it was computed by
    /// `explore::compute_robot_field`; other computations go through
    /// [`Self::unkeyed_robot_field`], which clears it.
    pub robot_field_key: Option<FieldKey>,
    /// Whether `robot_field` was searched only within the planning radius.
    pub robot_field_limited: bool,
    /// Fields computed for a robot ahead of its planning (the region auction computes every
    /// member's field on the fused map), index = robot; taken by
    /// `explore::compute_robot_field` while the key still matches the robot.
    pub prepared_fields: Vec<(Option<FieldKey>, DistanceField)>,
    /// Distance field from a region point, meeting point or corridor.
    pub aux_field: DistanceField,
    /// Distance fields from the orienteering sinks.
    pub sink_fields: Vec<DistanceField>,
    /// A* buffers (path extensions).
    pub astar: PathScratch,
    /// Frontier grouping buffers.
    pub frontier_scratch: FrontierScratch,
    /// Frontiers of the belief being planned on.
    pub frontiers: Vec<Frontier>,
    /// Gain per frontier.
    pub gains: Vec<f64>,
    /// Regions of the belief being planned on.
    pub regions: Vec<Region>,
    /// Region index per frontier.
    pub region_of: Vec<u32>,
    /// Per-candidate terms and utilities.
    pub d: Vec<f64>,
    /// Second distance term (alignment).
    pub r: Vec<f64>,
    /// Spread term.
    pub s: Vec<f64>,
    /// Utilities without the distance term.
    pub u_no_d: Vec<f64>,
    /// Full utilities.
    pub u: Vec<f64>,
    /// Claimed points of other robots.
    pub claimed: Vec<Cell>,
    /// A path being built.
    pub path: Vec<Cell>,
    /// Communication-point solver buffers.
    pub corridor: CorridorScratch,
    /// Orienteering solver buffers.
    pub vop: VopWorkspace,
}

impl Workspace {
    /// Buffers for grids of `geom`'s size and `max_sinks` orienteering sinks.
    pub fn new(geom: &GridGeometry, max_sinks: usize) -> Self {
        Self {
            fov: FovScratch::new(),
            robot_field: DistanceField::new(geom),
            robot_field_key: None,
            robot_field_limited: false,
            prepared_fields: Vec::new(),
            aux_field: DistanceField::new(geom),
            sink_fields: (0..max_sinks).map(|_| DistanceField::new(geom)).collect(),
            astar: PathScratch::new(geom),
            frontier_scratch: FrontierScratch::default(),
            frontiers: Vec::new(),
            gains: Vec::new(),
            regions: Vec::new(),
            region_of: Vec::new(),
            d: Vec::new(),
            r: Vec::new(),
            s: Vec::new(),
            u_no_d: Vec::new(),
            u: Vec::new(),
            claimed: Vec::new(),
            path: Vec::new(),
            corridor: CorridorScratch::default(),
            vop: VopWorkspace::default(),
        }
    }

    /// Computes `robot_field` from `source` over cells where `passable` holds, for a use
    /// other than one robot's own planning (a teammate's position on the leader's belief, a
    /// meeting point): the field is not that robot state's, so its key is cleared.
    pub fn unkeyed_robot_field(&mut self, passable: impl Fn(usize) -> bool, source: Cell) {
        self.robot_field.compute(passable, &[source], None);
        self.robot_field_key = None;
    }
}
