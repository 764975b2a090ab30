# The same byte stream over TCP: MobileSim (port 8101) or `p3dx-emu --tcp 8101`.
# `p3dxd --config config/tcp.yaml`; real time only (no --fast).
map: maps/fifth_floor.yaml
waypoints: maps/fifth_floor_mission.txt
initial_pose: [10.5, 9.0, -1.5708]

driver: tcp
tcp:
  host: 127.0.0.1
  port: 8101

control:
  rate_hz: 10
  v_ref: 0.3
  goal_tolerance: 0.15
  no_progress_timeout: 30
  link_timeout: 5
  limits: {v_max: 0.6, omega_max: 1.2, accel_max: 0.5, alpha_max: 2.5}

planner: {algorithm: quadtree, interp: pchip, margin: 0.1}

sonar:
  gain: 8.0e-5

localization:
  mode: mcl

telemetry:
  enabled: true
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"
