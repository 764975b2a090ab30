# A box closing the north corridor at x = 20: the only way to the lab is the other way round.
obstacles:
  - {at: [20.0, 19.5], length: 0.4, width: 1.9, yaw: 0}
