# The kitchen's surfaces, as a deployment's semantic map names them: what
# the robot may know of its room before it starts (DESIGN.md, "What the
# robot knows in advance"). Each is the rectangle of its top in the world's
# floor plan (x, y of two corners, m) and the top's height above the floor.
# No jars, chairs or other objects, no stand-points, no place spots: the
# robot finds those with its lidar and camera. Roles: worktop (jars are
# fetched from it), placement (they go there; exactly one), other.
surfaces:
  - {name: east_counter, role: worktop, min: [1.44, -0.78], max: [2.14, 1.65], height: 0.89}
  - {name: north_counter, role: worktop, min: [-0.41, 1.00], max: [1.45, 1.66], height: 0.89}
  - {name: kitchen_table, role: placement, min: [-1.15, -2.33], max: [-0.15, -0.53], height: 0.74}
  - {name: north_table, role: other, min: [-2.06, 1.01], max: [-0.36, 1.61], height: 0.80}
