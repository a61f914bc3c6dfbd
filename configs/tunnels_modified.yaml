# Parameters for the shipped map `tunnels_modified` (see docs/config.md for every field: unit, default, meaning).
# Shared by all three strategies; `mace run --map tunnels_modified` uses this file unless --config is given.
# windows.interval_steps, lookahead_steps and missed_limit were chosen by `mace tune` on seeds
# 100-119 (docs/tuning.md); everything else is SimConfig::scaled_for(the map's size).
team_size: 3
lidar_range_m: 200.0
gain_range_m: 60.0
comm:
  model: line_of_sight
  range_m: 200.0
multi_hop: true
speed_m_per_step: 1.0
step_duration_s: 1.0
coverage_target: 0.99
max_steps: 34525
frontier:
  min_cells: 4
  max_extent_m: 20.0
  track_radius_m: 4.0
  blacklist_steps: 50
exploration:
  region_radius_m: 69.05070600652827
  region_done_radius_m: 51.7880295048962
  map_change_cells: 1192
  region_weights:
    distance: 1.0
    gain: 0.5
    spread: 1.0
  frontier_weights:
    distance: 1.0
    gain: 0.3
    alignment: 0.5
    spread: 0.3
windows:
  interval_steps: 518
  lookahead_steps: 78
  slack_steps: 35
  wait_steps: 35
  missed_limit: 4
  forced_wait_steps: 138
  meeting_timeout_steps: 138
  graph_spacing_m: 5.0
  corridor_max_cells: 12
vop:
  max_frontiers: 25
  max_sinks: 3
