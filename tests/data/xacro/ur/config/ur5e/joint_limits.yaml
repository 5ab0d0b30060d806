# Joint limits of the ur5e-style test arm.
joint_limits:
  shoulder_pan:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 150
    max_position: 6.28318530718
    max_velocity: 3.14159265359
    min_position: -6.28318530718
  shoulder_lift:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 150
    max_position: 6.28318530718
    max_velocity: 3.14159265359
    min_position: -6.28318530718
  elbow:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 150
    max_position: 3.14159265359
    max_velocity: 3.14159265359
    min_position: -3.14159265359
  wrist_1:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 28
    max_position: 6.28318530718
    max_velocity: 3.14159265359
    min_position: -6.28318530718
  wrist_2:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 28
    max_position: 6.28318530718
    max_velocity: 3.14159265359
    min_position: -6.28318530718
  wrist_3:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 28
    max_position: 6.28318530718
    max_velocity: 3.14159265359
    min_position: -6.28318530718
