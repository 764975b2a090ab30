# A person walking the south corridor back and forth between x = 12 and x = 30 for the whole
# run, along its middle (the robot's own line), yielding (the default): they slow and stop when
# the robot is within about 1 m ahead of them and go on when it is clear. The robot meets them
# head-on on its way out and may overtake or meet them again.
people:
  - {from: [30.0, 5.5], to: [12.0, 5.5], speed: 0.8, radius: 0.25, start_delay: 20, back_and_forth: true}
