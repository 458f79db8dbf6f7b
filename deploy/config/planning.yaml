# tiago_planning settings (every key optional; these are the defaults).
cost_weight: 2.0           # A*: extra cost per metre in a cell of cspace value 99 (0: shortest path)
unknown_blocks: true       # unknown cells are not traversable
start_search_radius: 0.5   # m: an occupied start plans from the nearest free cell this close
goal_tolerance: 0.3        # m: an occupied goal moves to the nearest free cell this close
default_time_limit: 1.0    # s, OMPL planners, when the request gives 0
max_time_limit: 10.0       # s: requests asking for more are refused
seed: 1                    # OMPL's random generators
lockstep: true             # take part in the simulator's lockstep
