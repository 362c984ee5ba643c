# The free tube (paper section 3.3.2): a cylinder of D = 24 mm across the bed's 10 mm
# depth, of the particles' density (density ratio 1.0), read by pfc-rigidbody
# (rigidbody_service) as --input body.yaml. docs/rigidbody-service.md.
body:
  shape: cylinder
  radius: 0.012                # [m]
  length: 0.01                 # [m], the bed's depth
  density: 1000                # [kg/m3]: 4.52 g
  position: [0.044, 0.005, 0.06]   # centre at t = 0 [m]: 60 mm above the distributor
  orientation: [0.70710678, -0.70710678, 0, 0]   # the cylinder's axis (body z) along the world's y
  velocity: [0, 0, 0]
gravity: [0, 0, -9.81]         # [m/s2]; buoyancy comes with the fluid's traction
constraint:
  type: planar                 # moves in the x-z plane, turns about y only
  normal: [0, 1, 0]
walls:                         # the bed's distributor and side walls
  - name: floor
    point: [0, 0, 0]
    normal: [0, 0, 1]
  - name: left
    point: [0, 0, 0]
    normal: [1, 0, 0]
  - name: right
    point: [0.088, 0, 0]
    normal: [-1, 0, 0]
contact:                       # the particles' material (paper Table 2), walls of the same
  youngs_modulus: 1.0e8        # [Pa]
  poisson_ratio: 0.3
  wall_youngs_modulus: 1.0e8
  wall_poisson_ratio: 0.3
  restitution: 0.98
  friction: 0.1
  rolling_friction: 0.2
output:
  trajectory: trajectory.csv
