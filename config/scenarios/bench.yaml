# A bench the map does not know, against the north wall of the north corridor and reaching
# 0.1 m past its middle (0.9 m of the 1.8 m).
obstacles:
  - {at: [25.0, 19.95], length: 1.5, width: 0.9, yaw: 0}
