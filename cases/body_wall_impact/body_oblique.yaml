# Oblique impact with friction: the sphere of Chung & Ooi test 2 arrives at
# 0.2 m/s normal and 0.4 m/s tangential speed (63.4 degrees from the normal),
# friction 0.1, restitution 0.9, gravity off. The contact point slides
# throughout (v_t > 7/2 mu (1 + e) v_n), so the rigid-body impulse result is
# the reference (README.md).
body:
  shape: sphere
  radius: 0.1                  # [m]
  density: 2699                # [kg/m3]
  position: [0, 0, 0.10002]    # [m]
  velocity: [0.4, 0, -0.2]     # [m/s]
gravity: [0, 0, 0]
walls:
  - name: floor
    point: [0, 0, 0]
    normal: [0, 0, 1]
contact:
  youngs_modulus: 7.0e10       # [Pa]
  poisson_ratio: 0.33
  restitution: 0.9
  friction: 0.1
output:
  trajectory: run/trajectory_oblique.csv
