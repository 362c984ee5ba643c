# Chung & Ooi (2011) test 2: an aluminium-alloy sphere hits a rigid plane
# normally at 0.2 m/s, gravity off, with restitution 0.9: the rebound speed
# against the input. Keys: docs/rigidbody-service.md.
body:
  shape: sphere
  radius: 0.1                  # [m]
  density: 2699                # [kg/m3]
  position: [0, 0, 0.10002]    # 20 um above the floor [m]
  velocity: [0, 0, -0.2]       # [m/s]
gravity: [0, 0, 0]
walls:
  - name: floor
    point: [0, 0, 0]
    normal: [0, 0, 1]
contact:
  youngs_modulus: 7.0e10       # [Pa]
  poisson_ratio: 0.33
  restitution: 0.9
  friction: 0.0
output:
  trajectory: run/trajectory_e09.csv
