# Joint limits of the ur10e-style test arm (positions with xacro's unit tags).
joint_limits:
  shoulder_pan:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 330
    max_position: !degrees 360
    max_velocity: 2.0944
    min_position: !degrees -360
  shoulder_lift:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 330
    max_position: !degrees 360
    max_velocity: 2.0944
    min_position: !degrees -360
  elbow:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 150
    max_position: !degrees 180
    max_velocity: 3.14159265359
    min_position: !degrees -180
  wrist_1:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 56
    max_position: !degrees 360
    max_velocity: 3.14159265359
    min_position: !degrees -360
  wrist_2:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 56
    max_position: !degrees 360
    max_velocity: 3.14159265359
    min_position: !degrees -360
  wrist_3:
    has_effort_limits: true
    has_position_limits: true
    max_effort: 56
    max_position: !degrees 360
    max_velocity: 3.14159265359
    min_position: !degrees -360
