# The kitchen of the course project (Webots' default kitchen world as used
# by CU Boulder's CSCA 5342), from ../shared/facts/kitchen.md.
# World frame: x forward from the robot's start, y left, z up (REP-103).
# Metres, radians, kilograms. Boxes: `size` is the full extent, `position`
# the centre. Modelling choices where the facts are uncertain are marked
# (choice).
name: kitchen
# x/y rectangle that holds the whole room, walls included: maps and
# rasterisations cover this.
bounds: {min: [-2.5, -4.2], max: [2.5, 1.95]}

robot_start: {x: 0.0, y: 0.0, yaw: 0.0}

fixtures:
  # Walls, 0.20 m thick, 2.4 m high. The floor is the L of x in
  # [-2.25, 2.25] for y in [-1.95, 1.66], plus x in [-2.25, 1.25] for
  # y in [-3.92, -1.95]. The door (west, y near -1.45) is closed (choice).
  - {name: wall_north, size: [4.9, 0.2, 2.4], position: [0.0, 1.76, 1.2]}
  - {name: wall_south, size: [3.9, 0.2, 2.4], position: [-0.5, -4.02, 1.2]}
  - {name: wall_west, size: [0.2, 5.98, 2.4], position: [-2.35, -1.13, 1.2]}
  - {name: wall_east, size: [0.2, 4.06, 2.4], position: [2.35, -0.17, 1.2]}
  - {name: wall_inner, size: [0.2, 2.17, 2.4], position: [1.35, -3.025, 1.2]}
  - {name: wall_short, size: [1.1, 0.2, 2.4], position: [1.8, -2.05, 1.2]}

  # The counter with the jars (east side). Worktop top surface at z = 0.89.
  - {name: counter_top, size: [0.70, 2.43, 0.06], position: [1.79, 0.435, 0.86], colour: [0.85, 0.85, 0.82]}
  - {name: counter_plinth, size: [0.2, 2.2, 0.16], position: [1.55, -0.12, 0.08], colour: [0.25, 0.25, 0.25]}
  # Base cabinets under the worktop, set back from the plinth's front (choice).
  - {name: counter_cabinet, size: [0.60, 2.43, 0.67], position: [1.95, 0.435, 0.495], colour: [0.55, 0.35, 0.20]}
  - {name: wall_cabinet, size: [0.35, 2.2, 0.7], position: [2.075, -0.1, 1.75], colour: [0.55, 0.35, 0.20]}

  # North-wall counter with the sink and the oven (one block, choice).
  - {name: north_counter_top, size: [1.86, 0.66, 0.06], position: [0.52, 1.33, 0.86], colour: [0.85, 0.85, 0.82]}
  - {name: north_counter_cabinet, size: [1.86, 0.60, 0.83], position: [0.52, 1.36, 0.415], colour: [0.55, 0.35, 0.20]}
  - {name: sink, size: [0.5, 0.4, 0.02], position: [0.78, 1.33, 0.90], colour: [0.7, 0.7, 0.75]}

  - {name: fridge, size: [0.7, 0.7, 1.8], position: [1.8, -1.57, 0.9], colour: [0.9, 0.9, 0.92]}

  # Kitchen table (where the jars go): top at z = 0.74,
  # spans x -1.15..-0.15, y -2.33..-0.53; four legs.
  - {name: table_top, size: [1.0, 1.8, 0.04], position: [-0.65, -1.43, 0.72], colour: [0.75, 0.6, 0.4]}
  - {name: table_leg_1, size: [0.05, 0.05, 0.70], position: [-1.10, -2.28, 0.35]}
  - {name: table_leg_2, size: [0.05, 0.05, 0.70], position: [-0.20, -2.28, 0.35]}
  - {name: table_leg_3, size: [0.05, 0.05, 0.70], position: [-1.10, -0.58, 0.35]}
  - {name: table_leg_4, size: [0.05, 0.05, 0.70], position: [-0.20, -0.58, 0.35]}

  # Second table by the north wall, top at z = 0.8.
  - {name: table2_top, size: [1.7, 0.6, 0.04], position: [-1.21, 1.31, 0.78], colour: [0.75, 0.6, 0.4]}
  - {name: table2_leg_1, size: [0.05, 0.05, 0.76], position: [-2.01, 1.06, 0.38]}
  - {name: table2_leg_2, size: [0.05, 0.05, 0.76], position: [-0.41, 1.06, 0.38]}
  - {name: table2_leg_3, size: [0.05, 0.05, 0.76], position: [-2.01, 1.56, 0.38]}
  - {name: table2_leg_4, size: [0.05, 0.05, 0.76], position: [-0.41, 1.56, 0.38]}

# Chairs around the kitchen table: 0.42 x 0.42 seat at 0.45 m, four legs
# and a back (choice of shape). `enabled: false` removes them all (the
# course allows it for the base task).
chairs:
  enabled: true
  seat_size: [0.42, 0.42, 0.04]
  seat_height: 0.45
  leg_size: 0.04
  back_height: 0.45
  places:
    # The back is on the side away from the table centre.
    - {name: chair_1, x: -0.64, y: -0.50, yaw: -1.5708}
    - {name: chair_2, x: -0.64, y: -2.33, yaw: 1.5708}
    - {name: chair_3, x: -0.18, y: -1.87, yaw: 3.1416}
    - {name: chair_4, x: -1.09, y: -1.05, yaw: 0.0}
    - {name: chair_5, x: -0.18, y: -1.05, yaw: 3.1416}
    - {name: chair_6, x: -1.12, y: -1.87, yaw: 0.0}

# Jars: cylinders standing on the counter, `position` is the centre of the
# base. The gripper opens to 0.09 m, the jar's full diameter; the grasp zone
# is modelled 0.04 m in radius (choice, as facts/kitchen.md allows).
jars:
  - {name: honey_jar, label: honey, radius: 0.045, grasp_radius: 0.04, height: 0.115, mass: 0.5,
     colour: [0.839, 0.573, 0.106], position: [1.714, 0.704, 0.889], yaw: 0.0}
  - {name: jam_jar_1, label: jam_red, radius: 0.045, grasp_radius: 0.04, height: 0.115, mass: 0.5,
     colour: [0.55, 0.06, 0.06], lid_colour: [0.86, 0.88, 0.90], position: [1.712, -0.302, 0.889], yaw: 2.628}
  - {name: jam_jar_2, label: jam_purple, radius: 0.045, grasp_radius: 0.04, height: 0.115, mass: 0.5,
     colour: [0.8, 0.2, 0.8], lid_colour: [0.86, 0.88, 0.90], position: [1.926, 0.494, 0.889], yaw: 3.1416}

# Cereal boxes (for the non-prehensile bonus), 1 kg, standing tall (choice
# of orientation), base at the worktop surface.
boxes:
  - {name: cereal_box_1, size: [0.08, 0.20, 0.30], mass: 1.0, colour: [0.9, 0.75, 0.1], position: [2.025, 0.334, 0.889], yaw: 0.0}
  - {name: cereal_box_2, size: [0.08, 0.20, 0.30], mass: 1.0, colour: [0.2, 0.5, 0.9], position: [2.053, 0.038, 0.889], yaw: 0.0}
  - {name: cereal_box_3, size: [0.08, 0.20, 0.30], mass: 1.0, colour: [0.9, 0.3, 0.1], position: [1.860, -0.607, 0.889], yaw: 0.0}

# Where the jars count as placed: the kitchen table's top surface.
placement_surface: table_top

# Worktops, where jars may stand (the variant generator puts them there):
# the east counter first, then the north counter.
worktops: [counter_top, north_counter_top]

# Seeded sensor noise (the simulator's; the generated variants turn it on
# from level 2).
sensor_noise: false
