# Someone walking slowly ahead of the robot along the south corridor, the same way, 0.3 m south of
# the middle; the robot catches up after the lab door.
people:
  - {from: [12.5, 5.2], to: [33.0, 5.2], speed: 0.15, radius: 0.25, start_delay: 0, behavior: blind, back_and_forth: false}
