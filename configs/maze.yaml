# Parameters for the shipped map `maze` (see docs/config.md for every field: unit, default, meaning).
# Shared by all three strategies; `mace run --map maze` uses this file unless --config is given.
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
max_steps: 20000
frontier:
  min_cells: 4
  max_extent_m: 20.0
  track_radius_m: 4.0
  blacklist_steps: 50
exploration:
  region_radius_m: 40.0
  region_done_radius_m: 30.0
  map_change_cells: 400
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
  interval_steps: 450
  lookahead_steps: 45
  slack_steps: 20
  wait_steps: 20
  missed_limit: 4
  forced_wait_steps: 80
  meeting_timeout_steps: 80
  graph_spacing_m: 5.0
  corridor_max_cells: 12
vop:
  max_frontiers: 25
  max_sinks: 3
