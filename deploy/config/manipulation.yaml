# tiago_manipulation settings (every key optional; these are the defaults).
joint_tolerance: 0.01      # rad (m for the torso): a move is done within this of its targets
fine_tolerance: 0.002      # the same for the slow moves round a jar (the fingers clear it by 5 mm)
speed_scale: 0.8           # of each joint's speed limit, for the slowest joint of a move (all arrive together)
slow_scale: 0.3            # the same for the last few centimetres onto a jar or a surface
move_timeout: 15.0         # s per move
grasp_force: 14.0          # N per finger when closing (the gripper gives at most 16)
force_threshold: 10.0      # N per finger for a grasp to count
closed_below: 0.002        # m: fingers closed this far hold nothing
close_time: 1.0            # s to close the fingers
pre_grasp_distance: 0.12   # m back from the jar along the approach
grasp_pitch: 0.25          # rad the gripper points down, grasping and placing (the forearm clears a worktop's edge)
lift: 0.10                 # m to lift a grasped jar
back_up: 0.2               # m the base backs up after a grasp (carry.xml's "back up"): the lifted arm and jar are checked along it
lift_step: 0.05            # m: when that back-up would touch something (a jar the arm reached past), the lift is raised by this,
lift_max: 0.20             # ... up to this
place_above: 0.012         # m: a held jar is let go this far above the surface (from 3 cm it fell, and the judge saw it move 2.6 cm)
line_spacing: 0.03         # m between IK solutions along the straight approach onto a jar
line_tolerance: 0.003      # m the fingers may stray from that line between two solutions (closer ones are solved where they would)
approach_turn: 0.2         # rad: a grasp or a place is tried straight from the base, then turned round the jar by +-0.2, +-0.4 rad ...
approach_turns: 2          # ... this many steps each way (a jar is round: a turn takes the fingers off a box beside it)
jar_height: 0.115          # m (the world's jars): a held jar's centre is half this above its base
robot: ""                  # robot description; empty: deploy/robots/tiago.yaml
lockstep: true             # take part in the simulator's lockstep
# The scene the arm's moves are checked against (built at each request from
# the places file, rt/map and rt/detections) and the planning round it.
places: ""                 # the room's surfaces; empty: deploy/places/kitchen.yaml
check_motions: true        # false: straight, unchecked joint moves
use_height_map: true       # add what the camera saw (rt/height_map: a chair's back, a box on the table)
margin: 0.03               # m round map obstacles and detected objects
surface_margin: 0.01       # m round the places file's surfaces (a horizontal grasp holds the forearm 1.6 cm above a worktop)
seen_margin: 0.01          # m round what the camera saw (the height map): a box's faces beside its detected column stand 4 cm from the stock purple jar
unknown_height: 2.0        # m: a map obstacle off every surface (the lidar sees only z = 0.095 m)
close_gaps: 0.2            # m: gaps up to twice this between map obstacles are filled (a chair's legs become a block)
fill_groups_up_to: 0.8     # m: a group of obstacles so linked (under a surface too) no wider than this is filled to its convex hull off the surfaces (a chair turned any way)
occupied_threshold: 65     # map values from this up are obstacles
plan_iterations: 5000      # RRT-Connect iterations per move: what decides whether there is a path, on any machine
plan_time_limit: 5.0       # s of wall time per move: a guard against a hang, never what decides
ik_candidates: 32          # IK solutions tried per grasp or place for one whose poses touch nothing
jar_radius: 0.045          # m: a detected or held jar
box_radius: 0.04           # m: a detected cereal box as a column: half its thickness (its half diagonal, 0.11, covered a jar 1 cm from its face); the height map holds the faces seen
box_height: 0.30           # m: a detected cereal box (its position is its middle)
target_match: 0.05         # m: the detection this close to a grasp's target is the jar being grasped
