# Three people walking together down the west corridor ahead of the robot, slower than it
# (0.15 m/s), two side by side and one behind: they fill the corridor, so the robot follows them
# until they turn off at its end (they leave 1 s after arriving).
people:
  - {from: [5.1, 18.0], to: [5.1, 7.0], speed: 0.15, radius: 0.25, start_delay: 250, duration: 1, back_and_forth: false}
  - {from: [5.9, 18.0], to: [5.9, 7.0], speed: 0.15, radius: 0.25, start_delay: 250, duration: 1, back_and_forth: false}
  - {from: [5.5, 18.8], to: [5.5, 7.8], speed: 0.15, radius: 0.25, start_delay: 250, duration: 1, back_and_forth: false}
