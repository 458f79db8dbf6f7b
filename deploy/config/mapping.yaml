# tiago_mapping settings (every key optional; these are the defaults).
resolution: 0.025          # m per cell
min: [-2.5, -4.2]          # m, the rectangle mapped at first (the kitchen's bounds)
max: [2.5, 1.95]
grow: true                 # extend the grid when a beam ends outside it
publish_period: 0.25       # s of simulation time between publications on map and cspace
margin: 0.08               # m added to the footprint radius (robot file) in the cspace; the tucked elbow (arm_4_link) reaches 0.405 m from the base centre, so a turn in place closer than that to a wall can touch it
pass_margin: 0.03          # m: from here up to margin the cspace is 99, floor the robot only passes through (a gap between chairs); its goals, stand poses and turns keep the whole margin. 3 cm: three times the gps's sigma
cost_radius: 0.6           # m from an obstacle where the cspace's cost gradient ends
cost_scaling: 6.0          # 1/m, cost = 99 * exp(-scaling * (clearance - radius - margin)), at most 98
unknown_is_obstacle: false # unseen cells stay unknown (-1) in the cspace: the planner tells an unseen goal from an occupied one, and blocks unseen floor unless a request explores
robot: ""                  # robot description; empty: deploy/robots/tiago.yaml
places: ""                 # the room's surfaces, solid in the cspace (the lidar's plane passes under a worktop's overhang and a table's top); empty: deploy/places/kitchen.yaml
load: ""                   # map YAML to start from; empty: an empty map
save: ""                   # map YAML to write on exit (and every save_period), with <stem>_cspace.yaml
save_period: 5.0           # s of simulation time between saves; 0: only on exit. compose starts a mapping
                           # service that died again from the last one
lockstep: true             # take part in the simulator's lockstep
# What the head camera saw standing on the floor (perception's height_map,
# as it was 0.5 s before the tick) is solid in the cspace too: a chair's
# seat, a box below the lidar's plane, a table the places file does not
# know. The height map lowers a cell where a frame sees through its old top.
seen_layer:
  enabled: true
  floor_margin: 0.05       # m: seen lower than this is floor
  solid_margin: 0.08       # m: seen this near a surface of the places file is that surface (solid already)
