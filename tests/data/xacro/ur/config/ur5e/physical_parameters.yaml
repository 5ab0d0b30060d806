# Masses and inertias of the ur5e-style test arm (approximations).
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
      ixx: 0.00573333
      iyy: 0.00579067
      izz: 0.0072
      ixy: 5.73e-05
      ixz: 0.0
      iyz: -2.87e-05
  shoulder:
    mass: 3.761
    center_of_mass:
      x: 0
      y: 0
      z: 0
      roll: 0
      pitch: 0
      yaw: 0
    radius: 0.06
    length: 0.15
  upper_arm:
    mass: 8.058
    center_of_mass:
      x: -0.2125
      y: 0
      z: 0.1333
      roll: 0
      pitch: 1.570796327
      yaw: 0
    radius: 0.06
    length: 0.425
  forearm:
    mass: 2.846
    center_of_mass:
      x: -0.1961
      y: 0
      z: 0.0165
      roll: 0
      pitch: 1.570796327
      yaw: 0
    radius: 0.06
    length: 0.3922
  wrist_1:
    mass: 1.37
    center_of_mass:
      x: 0
      y: 0
      z: 0
      roll: 0
      pitch: 0
      yaw: 0
    radius: 0.06
    length: 0.12
  wrist_2:
    mass: 1.3
    center_of_mass:
      x: 0
      y: 0
      z: 0
      roll: 0
      pitch: 0
      yaw: 0
    radius: 0.06
    length: 0.12
  wrist_3:
    mass: 0.365
    center_of_mass:
      x: 0
      y: 0
      z: -0.0229
      roll: 0
      pitch: 0
      yaw: 0
    inertia:
      ixx: 0.000377167
      iyy: 0.000380938
      izz: 0.000657
      ixy: 3.77e-06
      ixz: 0.0
      iyz: -1.89e-06
