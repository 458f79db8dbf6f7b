# The mapping phase's route through the kitchen (tiago_route, and the
# mission's mapping phase). Goals are planned on the map as it grows, so
# each must be visible from somewhere on the way there: the first turn
# looks behind the start. `to: [x, y]` or `[x, y, yaw]` (m, m, rad);
# `turn: yaw` turns in place.
start_after: 1.5      # s: the first map is published at 1 s
retries: 2
retry_after: 1.0
step_timeout: 120
steps:
  - {turn: 3.1416}            # look west, behind the start
  - {turn: -1.5708}           # and south
  - {to: [0.65, -1.2]}        # between the table's chairs and the fridge
  - {to: [0.45, -2.9]}        # into the south part of the L
  - {to: [-1.5, -3.3]}        # its south-west corner
  - {to: [-1.77, -1.45]}      # up the west side, past the chairs
  - {to: [-1.55, 0.45]}       # north-west, below the second table
  - {to: [0.3, 0.45, 0.0]}    # back to the middle, facing the jar counter
