# A person stepping out of an office door on the south side of the south corridor and crossing
# it just ahead of the robot, blind (it does not wait for the robot).
people:
  - {from: [16.0, 4.7], to: [16.0, 6.3], speed: 0.5, radius: 0.25, start_delay: 31, behavior: blind, back_and_forth: false}
