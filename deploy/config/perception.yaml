# tiago_perception settings: what each object looks like to the head
# camera. HSV as OpenCV has it: hue 0..179 (half degrees; a range whose
# lower hue is above its upper wraps through 0, as red does), saturation
# and value 0..255. The colours are the world file's; shading only scales
# them, so hue and saturation hold, and value drops to 45 % on faces turned
# from the light. Saturation floors keep out the wooden table (S 119), the
# chairs (142) and the cabinets (162, hue 13).
track_gate: 0.08           # m: a sighting this close to a track of its label is the same object (a class's half_length if larger: a box seen in part)
forget_after: 3            # images running that see through a track's place (a jar carried away) before it is forgotten
empty_beyond: 0.06         # m past a track's place a depth must be to see through it (a jar's radius and the noise)
classes:
  - {object_class: jar, label: honey, hsv_min: [16, 190, 40], hsv_max: [22, 255, 255], radius: 0.045, height: 0.115}
  - {object_class: jar, label: jam_red, hsv_min: [174, 190, 30], hsv_max: [4, 255, 255], radius: 0.045, height: 0.115}
  - {object_class: jar, label: jam_purple, hsv_min: [145, 150, 40], hsv_max: [155, 255, 255], radius: 0.045, height: 0.115}
  - {object_class: cereal_box, label: cereal_yellow, hsv_min: [23, 190, 40], hsv_max: [28, 255, 255], radius: 0.04, cylinder: false, half_length: 0.10}
  - {object_class: cereal_box, label: cereal_blue, hsv_min: [102, 150, 40], hsv_max: [112, 255, 255], radius: 0.04, cylinder: false, half_length: 0.10}
  - {object_class: cereal_box, label: cereal_orange, hsv_min: [5, 190, 40], hsv_max: [10, 255, 255], radius: 0.04, cylinder: false, half_length: 0.10}
robot: ""                  # robot description; empty: deploy/robots/tiago.yaml
lockstep: true             # take part in the simulator's lockstep
# The 2.5-D height map published on height_map: a frame that puts
# min_points points in a cell sees it, at the min_points-th highest; a cell
# rises to that at once, and goes down only where the frame looked through
# its old top (services/perception/height_map.hpp).
height_map:
  resolution: 0.025        # m per cell
  min: [-2.5, -4.2]        # m, the rectangle covered (the kitchen's bounds)
  max: [2.5, 1.95]
  stride: 2                # every 2nd pixel of every 2nd row (160 x 120 points a frame)
  min_range: 0.3           # m of depth: nearer is the robot's own arm
  max_range: 3.5           # m of depth: farther is too sparse and noisy
  min_points: 2            # a cell needs this many points in a frame to be seen; its height is the 2nd highest
  body_margin: 0.05        # m added to the footprint radius and to each link's shapes: points there are the robot
  load_radius: 0.1         # m about the grasp point: a jar in the gripper is the robot's too
  publish_period: 0.5      # s of simulation time between publications
  ceiling: 1.3             # m: points higher up are left out (a wall cabinet would hide the worktop under it)
  object_margin: 0.03      # m round a detected jar (this frame's sighting, its track): its points are the jar's, not cells (no more than manipulation's margin)
