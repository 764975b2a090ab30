# A blind person walking the north corridor eastwards, 0.4 m north of its middle (people keep
# to one side), towards the robot coming west: it does not see the robot and never stops.
people:
  - {from: [7.0, 19.9], to: [34.0, 19.9], speed: 0.6, radius: 0.25, start_delay: 170, behavior: blind, back_and_forth: false}
