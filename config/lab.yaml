# The fifth-floor lap: out of the lab, around the four corridors, back into the lab, in the
# simulator in real time. `p3dxd --config config/lab.yaml --fast` runs it in simulated time.
# Every key is documented in the README (the daemon section); paths are relative to this file.
map: ../maps/fifth_floor.yaml
waypoints: ../maps/fifth_floor_mission.txt
# initial_pose: [10.5, 9.0, -1.5708]   # absent: the first waypoint, facing the second

driver: sim

control:
  rate_hz: 10
  v_ref: 0.3
  b: 20
  xi: 0.7
  law: linear
  goal_tolerance: 0.15
  no_progress_timeout: 30
  realtime_priority: 50   # SCHED_FIFO for the loop thread in real time (best effort; 0: off)
  wake_spin_us: 300       # in real time, spin the last 300 us to each cycle (docs/daemon.md)
  limits: {v_max: 0.6, omega_max: 1.2, accel_max: 0.5, alpha_max: 2.5}

planner:
  algorithm: quadtree
  interp: pchip
  margin: 0.1

sonar:
  enabled: true
  level1_mm: 450
  level2_side_mm: 250
  level2_front_mm: 350
  gain: 8.0e-5     # rad/s per deg*mm (tuned: 7 cm past an unmapped bench)

localization:
  mode: mcl
  mcl:
    # The readings of the last 8 m against the map: a robot carried or lost is found again
    # while it drives; what the map cannot explain is left out (docs/localization.md, "Path check").
    path_check: true
    path_unmapped: true

sim:
  realtime: true
  seed: 1
  odometry_error: field

telemetry:
  enabled: true
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"
  queue_size: 256
