# tiago_navigation settings (every key optional; these are the defaults).
p1: 4.0                    # the seed's heading gain: wheel rad/s per rad of heading error
p2: 10.0                   # the seed's distance gain: wheel rad/s per m (the seed used 2; see controller.hpp)
max_wheel_speed: 10.15     # rad/s (1.0 m/s)
max_wheel_acceleration: 5.0  # rad/s^2
lookahead: 0.35            # m along the path to the steering point
position_tolerance: 0.02   # m, when a request gives none
heading_tolerance: 0.035   # rad (2 degrees), when a request gives none
stop_margin: 0.02          # m kept between the footprint and what the lidar sees ahead
obstacle_horizon: 1.5      # m ahead along the path to look for what the lidar sees on it
path_margin: 0.01          # m a path must keep between the footprint and what the lidar sees (else: a new path)
goal_margin: 0.05          # m the end of a path must keep so (else a new path, whose end the planner moves; under mapping's margin)
replan_after: 0.5          # s between requests for a new path while the way stays blocked
blocked_timeout: 10.0      # s blocked before giving up (NAV_BLOCKED)
plan_timeout: 10.0         # s of simulation time for a plan request
speed_for_timeout: 0.1     # m/s: a goal times out after its length / this + 20 s
feedback_period: 0.2       # s between feedback messages
robot: ""                  # robot description; empty: deploy/robots/tiago.yaml
lockstep: true             # take part in the simulator's lockstep
places: ""                 # the room's surfaces; empty: deploy/places/kitchen.yaml (what the camera sees near one is that surface)
# What the head camera saw standing on the floor (perception's height_map,
# as it was 0.5 s before the tick) is in the way as the lidar's returns are:
# the guard and the path's checks see a chair's seat and a box below the
# lidar's plane. The same rules as tiago_mapping's seen_layer.
seen_layer:
  enabled: true
  floor_margin: 0.05       # m: seen lower than this is floor
  solid_margin: 0.08       # m: seen this near a surface of the places file is that surface
seen_range: 2.5            # m from the robot within which seen cells count
