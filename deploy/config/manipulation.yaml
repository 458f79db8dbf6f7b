# tiago_manipulation settings (every key optional; these are the defaults).
joint_tolerance: 0.01      # rad (m for the torso): a move is done within this of its targets
speed_scale: 0.8           # of each joint's speed limit, for the slowest joint of a move (all arrive together)
slow_scale: 0.3            # the same for the last few centimetres onto a jar or a surface
move_timeout: 15.0         # s per move
grasp_force: 14.0          # N per finger when closing (the gripper gives at most 16)
force_threshold: 10.0      # N per finger for a grasp to count
closed_below: 0.002        # m: fingers closed this far hold nothing
close_time: 1.0            # s to close the fingers
pre_grasp_distance: 0.12   # m back from the jar along the horizontal approach
lift: 0.10                 # m to lift a grasped jar
place_above: 0.03          # m: a held jar is let go this far above the surface
jar_height: 0.115          # m (the world's jars): a held jar's centre is half this above its base
robot: ""                  # robot description; empty: deploy/robots/tiago.yaml
lockstep: true             # take part in the simulator's lockstep
