# A person standing in the east corridor, 0.3 m east of its middle, for 30 s from t = 115 s (the
# robot comes by at about 130 s), then leaving.
people:
  - {from: [34.8, 12.0], to: [34.8, 12.0], speed: 0, radius: 0.25, start_delay: 115, duration: 30, back_and_forth: false}
