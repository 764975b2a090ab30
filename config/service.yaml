# p3dxd as a service on the simulated fifth floor (docs/service.md): no mission of its own; it
# starts idle at initial_pose and waits for goals from p3cmd. Commands that move the robot are
# accepted only when signed by a key listed under commands.keys:
#   p3cmd keygen ~/.config/p3dx/operator        # once
#   p3dxd --config config/service.yaml --set 'commands.keys=[/home/me/.config/p3dx/operator.pub]'
#   p3cmd --key ~/.config/p3dx/operator goto 20 5.5
map: ../maps/fifth_floor.yaml
initial_pose: [10.5, 9.0, -1.5708]   # in the lab, facing its door
driver: sim
robot:
  name: p3dx
commands:
  keys: []              # public key files (p3cmd keygen FILE writes FILE.pub); none: view only
  unsigned_stop: true   # stop needs no signature (it cannot move the robot)
  max_clock_skew: 30    # s: a command older or newer than this is refused as stale
service:
  progress_period: 5    # s between progress lines while tracking
control:
  rate_hz: 10
  v_ref: 0.3
  b: 20
  xi: 0.7
  goal_tolerance: 0.15
  limits: {v_max: 0.6, omega_max: 1.2, accel_max: 0.5, alpha_max: 2.5}
planner:
  algorithm: quadtree
  interp: pchip
  margin: 0.1
localization:
  mode: mcl
sim:
  realtime: true
  seed: 1
  odometry_error: field
telemetry:
  enabled: true
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"
