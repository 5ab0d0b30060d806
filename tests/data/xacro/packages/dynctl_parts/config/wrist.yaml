# The wrist of dynctl's nested-include test robot.
body:
  mass: 0.45
  com_text: "0 0 0.04"
  inertia:
    xx: 0.0011
    yy: 0.0011
    zz: 0.0004
axis: [1, 0, 0]
limits:
  lower_deg: -120
  upper_deg: 120
  effort: 12.5
  velocity: 4
