# Masses and inertias of the ur10e-style test arm (approximations).
inertia_parameters:
  base:
    mass: 4.0
    center_of_mass:
      x: 0
      y: 0
      z: 0.03
      roll: 0
      pitch: 0
      yaw: 0
    inertia:
      ixx: 0.00775833
      iyy: 0.00783592
      izz: 0.01125
      ixy: 7.76e-05
      ixz: 0.0
      iyz: -3.88e-05
  shoulder:
    mass: 7.369
    center_of_mass:
      x: 0
      y: 0
      z: 0
      roll: 0
      pitch: 0
      yaw: 0
    radius: 0.075
    length: 0.15
  upper_arm:
    mass: 13.051
    center_of_mass:
      x: -0.30635
      y: 0
      z: 0.17415
      roll: 0
      pitch: 1.570796327
      yaw: 0
    radius: 0.075
    length: 0.6127
  forearm:
    mass: 3.989
    center_of_mass:
      x: -0.285775
      y: 0
      z: 0.0165
      roll: 0
      pitch: 1.570796327
      yaw: 0
    radius: 0.075
    length: 0.57155
  wrist_1:
    mass: 2.1
    center_of_mass:
      x: 0
      y: 0
      z: 0
      roll: 0
      pitch: 0
      yaw: 0
    radius: 0.075
    length: 0.12
  wrist_2:
    mass: 1.98
    center_of_mass:
      x: 0
      y: 0
      z: 0
      roll: 0
      pitch: 0
      yaw: 0
    radius: 0.075
    length: 0.12
  wrist_3:
    mass: 0.615
    center_of_mass:
      x: 0
      y: 0
      z: -0.0229
      roll: 0
      pitch: 0
      yaw: 0
    inertia:
      ixx: 0.000946844
      iyy: 0.000956312
      izz: 0.00172969
      ixy: 9.47e-06
      ixz: 0.0
      iyz: -4.73e-06
