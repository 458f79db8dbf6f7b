# The PAL Tiago (PMB-2 base, torso lift, 7-DOF arm, 2-DOF head, parallel
# gripper), from ../shared/facts/tiago.md. The simulator and the robot's
# services (manipulation, perception) read this one file, so the model and
# the controllers cannot drift apart. Metres, radians, kilograms, seconds.
# Joint origins are relative to the parent link; rpy = roll, pitch, yaw
# about fixed X, Y, Z; every joint moves about or along its local z axis.
name: tiago

base:
  wheel_radius: 0.0985          # m
  wheel_separation: 0.4044      # m, track
  wheel_width: 0.04             # m
  max_wheel_speed: 10.15        # rad/s (about 1.0 m/s)
  max_wheel_acceleration: 5.08  # rad/s^2
  footprint_radius: 0.265       # m
  height: 0.276                 # m
  mass: 28.3                    # kg
  wheel_mass: 1.82              # kg
  base_link_height: 0.0985      # m, base_footprint -> base_link

# The kinematic tree below base_link. `mass` is the child link's mass;
# `shapes` are its geometry for ray casting and contact (in the child
# link's frame): box (size = full extents), cylinder (radius, length along
# local z) or sphere (radius).
joints:
  - {name: torso_fixed_joint, type: fixed, parent: base_link, child: torso_fixed_link,
     xyz: [-0.062, 0, 0.193], rpy: [0, 0, 0], mass: 14.01,
     shapes: [{shape: box, size: [0.26, 0.30, 0.60], xyz: [0, 0, 0.30]}]}
  - {name: torso_lift_joint, type: prismatic, parent: torso_fixed_link, child: torso_lift_link,
     xyz: [0, 0, 0.597], rpy: [0, 0, 0], lower: 0.0, upper: 0.35, velocity: 0.07, effort: 2000, mass: 6.93,
     shapes: [{shape: box, size: [0.24, 0.28, 0.22], xyz: [0, 0, -0.06]}]}
  - {name: arm_1_joint, type: revolute, parent: torso_lift_link, child: arm_1_link,
     xyz: [0.15505, 0.014, -0.151], rpy: [0, 0, -1.5707963268], lower: 0.07, upper: 2.68, velocity: 1.95, effort: 43, mass: 1.563,
     shapes: [{shape: cylinder, radius: 0.055, length: 0.10, xyz: [0, 0, -0.03]}]}
  - {name: arm_2_joint, type: revolute, parent: arm_1_link, child: arm_2_link,
     xyz: [0.125, 0.0195, -0.031], rpy: [1.5707963268, 0, 0], lower: -1.50, upper: 1.02, velocity: 1.95, effort: 43, mass: 1.8,
     shapes: [{shape: sphere, radius: 0.06, xyz: [0, 0, 0]}]}
  - {name: arm_3_joint, type: revolute, parent: arm_2_link, child: arm_3_link,
     xyz: [0.0895, 0, -0.0015], rpy: [-1.5707963268, 0, 1.5707963268], lower: -3.46, upper: 1.50, velocity: 2.35, effort: 26, mass: 1.8,
     shapes: [{shape: cylinder, radius: 0.05, length: 0.20, xyz: [0, 0, -0.11]}]}
  - {name: arm_4_joint, type: revolute, parent: arm_3_link, child: arm_4_link,
     xyz: [-0.02, -0.027, -0.222], rpy: [-1.5707963268, -1.5707963268, 0], lower: -0.32, upper: 2.29, velocity: 2.35, effort: 26, mass: 1.433,
     shapes: [{shape: sphere, radius: 0.05, xyz: [0, 0, 0]},
              {shape: box, size: [0.14, 0.07, 0.07], xyz: [-0.08, 0.015, 0.02]}]}
  - {name: arm_5_joint, type: revolute, parent: arm_4_link, child: arm_5_link,
     xyz: [-0.162, 0.02, 0.027], rpy: [1.5707963268, -1.5707963268, -1.5707963268], lower: -2.07, upper: 2.07, velocity: 1.95, effort: 3, mass: 1.656,
     shapes: [{shape: cylinder, radius: 0.045, length: 0.13, xyz: [0, 0, 0.07]}]}
  - {name: arm_6_joint, type: revolute, parent: arm_5_link, child: arm_6_link,
     xyz: [0, 0, 0.15], rpy: [0, -1.5707963268, -1.5707963268], lower: -1.39, upper: 1.39, velocity: 1.76, effort: 6.6, mass: 0.370,
     shapes: [{shape: sphere, radius: 0.04, xyz: [0, 0, 0]}]}
  - {name: arm_7_joint, type: revolute, parent: arm_6_link, child: arm_7_link,
     xyz: [0, 0, 0], rpy: [1.5707963268, 0, 1.5707963268], lower: -2.07, upper: 2.07, velocity: 1.76, effort: 6.6, mass: 0.234,
     shapes: [{shape: cylinder, radius: 0.035, length: 0.04, xyz: [0, 0, 0.025]}]}
  - {name: arm_tool_joint, type: fixed, parent: arm_7_link, child: arm_tool_link,
     xyz: [0, 0, 0.046], rpy: [1.5707963268, -1.5707963268, 3.1415926536], mass: 0.0}
  # The gripper body, in arm_tool_link: its x axis points out of the wrist.
  - {name: gripper_joint, type: fixed, parent: arm_tool_link, child: gripper_link,
     xyz: [0.01, 0, 0], rpy: [0, 0, 0], mass: 0.603,
     shapes: [{shape: box, size: [0.08, 0.11, 0.06], xyz: [0.04, 0, 0]}]}
  # Two fingers slide along the gripper's y axis, each 0 (closed) .. 0.045 (open).
  - {name: gripper_left_finger_joint, type: prismatic, parent: gripper_link, child: gripper_left_finger_link,
     xyz: [0.12, 0, 0], rpy: [-1.5707963268, 0, 0], lower: 0.0, upper: 0.045, velocity: 0.05, effort: 16, mass: 0.110,
     shapes: [{shape: box, size: [0.05, 0.02, 0.01], xyz: [0, 0, 0.005]}]}
  - {name: gripper_right_finger_joint, type: prismatic, parent: gripper_link, child: gripper_right_finger_link,
     xyz: [0.12, 0, 0], rpy: [1.5707963268, 0, 0], lower: 0.0, upper: 0.045, velocity: 0.05, effort: 16, mass: 0.110,
     shapes: [{shape: box, size: [0.05, 0.02, 0.01], xyz: [0, 0, 0.005]}]}
  - {name: head_1_joint, type: revolute, parent: torso_lift_link, child: head_1_link,
     xyz: [0.182, 0, 0], rpy: [0, 0, 0], lower: -1.24, upper: 1.24, velocity: 3.0, effort: 5, mass: 0.62,
     shapes: [{shape: cylinder, radius: 0.04, length: 0.09, xyz: [0, 0, 0.045]}]}
  - {name: head_2_joint, type: revolute, parent: head_1_link, child: head_2_link,
     xyz: [0.005, 0, 0.098], rpy: [1.5707963268, 0, 0], lower: -0.98, upper: 0.79, velocity: 3.0, effort: 5, mass: 0.66,
     shapes: [{shape: box, size: [0.16, 0.12, 0.24], xyz: [0.03, 0.06, 0]}]}

# Frames fixed to a link, with no mass of their own.
frames:
  # Where the fingers close on an object: between the finger pads, at their middle.
  - {name: grasp_frame, parent: gripper_link, xyz: [0.12, 0, 0], rpy: [0, 0, 0]}
  # Where the robot puts the axis of a jar it grasps, and holds it: 1.5 cm
  # out from the pads' middle, so that the 5 cm pads reach 1 cm past the
  # axis, not 2.5 cm (they clear a box that stands 1.2 cm behind a jar), and
  # the arm reaches 1.5 cm further. The pads still close on the jar's widest
  # part, 1.5 cm inside their tips.
  - {name: hold_frame, parent: gripper_link, xyz: [0.135, 0, 0], rpy: [0, 0, 0]}
  # The base lidar (Hokuyo URG-04LX-UG01), x forward.
  - {name: base_laser_link, parent: base_link, xyz: [0.202, 0, -0.004], rpy: [0, 0, 0]}
  # The head camera, x forward, y left, z up (not the optical frame).
  - {name: head_camera_link, parent: head_2_link, xyz: [0.0908, 0.08, 0], rpy: [-1.5707963268, 0, 0]}

lidar:
  frame: base_laser_link
  beams: 667
  field_of_view: 4.18879        # rad, 240 deg, centred straight ahead
  range_min: 0.2                # m
  range_max: 5.6                # m
  rate: 10                      # Hz
  # Noise, when the simulator's sensor noise is on (seeded; off: exact).
  # The URG-04LX's datasheet gives +-30 mm below 1 m and 3 % beyond; 1 cm
  # sigma and 1 % of beams lost (dark or glancing surfaces) are our choice.
  noise_sigma: 0.01             # m, Gaussian on each return
  dropout: 0.01                 # probability that a beam returns nothing

camera:
  frame: head_camera_link
  width: 320                    # px
  height: 240                   # px
  horizontal_fov: 1.04          # rad (Orbbec Astra)
  depth_min: 0.3                # m
  depth_max: 8.0                # m
  rate: 5                       # Hz
  # Depth noise when the simulator's noise is on: Gaussian along the optical
  # axis, sigma(z) = base + quadratic (z - offset)^2, the axial model that
  # Nguyen, Izadi and Lovell measured for a structured-light RGB-D camera
  # ("Modeling Kinect Sensor Noise for Improved 3D Reconstruction and
  # Tracking", 3DIMPVT 2012: 0.0012 + 0.0019 (z - 0.4)^2 m); Tiago's
  # Astra works on the same principle. 1.5 mm at 0.8 m, 8.6 mm at 2.2 m.
  depth_noise_base: 0.0012      # m
  depth_noise_quadratic: 0.0019 # 1/m
  depth_noise_offset: 0.4       # m

# Where the base is, from the simulator's gps, compass and odom topics.
# Noise when the simulator's sensor noise is on: 1 cm and 0.005 rad
# (0.3 deg), about what a laser localisation on a good map reports, and
# wheel odometry with each wheel's radius 1 % off (worn or loaded tyres).
localisation:
  gps_sigma: 0.01               # m, Gaussian on x and y each
  compass_sigma: 0.005          # rad, Gaussian on the heading
  odometry_sigma: 0.01          # of each wheel's radius, drawn once a run

gripper:
  finger_joints: [gripper_left_finger_joint, gripper_right_finger_joint]
  grasp_force_threshold: 10.0   # N per finger: a grasp holds above this

# A run begins with the robot parked as a real one is: arm tucked in.
start_pose: tucked

# Named poses: torso lift, arm_1..arm_7 (and head), from course solutions;
# starting points tuned later (facts/tiago.md).
poses:
  # The carry pose. The tucked elbow reaches 0.30 m ahead of the base
  # centre, past the footprint: the torso at 0.15 holds it 1.04 m up,
  # clear of worktops (0.89 m) and chair backs (0.90 m) the base drives up to.
  tucked: {torso_lift_joint: 0.15, arm_1_joint: 0.71, arm_2_joint: 1.02, arm_3_joint: -2.815, arm_4_joint: 1.011,
           arm_5_joint: 0.0, arm_6_joint: 0.0, arm_7_joint: 0.0, head_1_joint: 0.0, head_2_joint: 0.0}
  drive: {torso_lift_joint: 0.35, arm_1_joint: 1.60, arm_2_joint: 0.785, arm_3_joint: -2.815, arm_4_joint: 0.8854,
          arm_5_joint: 0.0, arm_6_joint: 0.0, arm_7_joint: 1.5708, head_1_joint: 0.0, head_2_joint: -0.3}
  look_at_counter: {head_1_joint: 0.0, head_2_joint: -0.55}
  # Arm stretched out to the robot's right, fingers closing horizontally,
  # grasp point about 0.97 m from the base centre at 0.81 m (torso 0.1).
  reach_side: {torso_lift_joint: 0.1, arm_1_joint: 0.6, arm_2_joint: 0.0, arm_3_joint: 0.0, arm_4_joint: 0.0,
               arm_5_joint: 0.0, arm_6_joint: 0.0, arm_7_joint: 0.0}
