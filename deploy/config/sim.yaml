# tiago_sim settings (every key optional; these are the defaults).
# Command-line options override them.
world: ""                 # world file; empty: deploy/worlds/kitchen.yaml
robot: ""                 # robot file; empty: deploy/robots/tiago.yaml
mode: lockstep            # lockstep | realtime
control_period: 0.01      # s of simulation time per step
real_time_factor: 1.0     # realtime mode: simulated s per wall s
ack_timeout: 10.0         # s of wall time a silent synchronous participant holds the clock (one that died
                          # and that compose starts again is back within 4 s), then it is dropped
duration: 0.0             # s of simulation time to run, 0 = until stopped
wait_for: 0               # lockstep: synchronous participants to wait for before time starts
wait_timeout: 30.0        # s of wall time to wait for them
camera: true              # render and publish the head camera
sensor_noise: world       # world | on | off: seeded noise on gps, compass, lidar (with dropouts) and depth, with
                          # the robot file's figures; world: as the world file's `sensor_noise` says (off by default)
lidar_noise: 0.0          # m, Gaussian; > 0: the lidar's noise whatever sensor_noise says
seed: 1                   # seeds every random generator of the simulation
command_timeout: 0.25     # s of simulation time: a wheel command older than this stops the base (a base
                          # controller's command timeout; clients repeat theirs every tick); 0: never
snapshot_dir: ""          # write top-down and head-camera PNGs at start and end here
stop_on_leave: false      # lockstep: stop when a synchronous participant leaves (the run's driver is done)
