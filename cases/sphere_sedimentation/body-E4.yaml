# The sphere of ten Cate et al. 2002 (nylon, D = 15 mm, rho 1120) for experiment E4,
# read by pfc-rigidbody (rigidbody_service) as --input body-E4.yaml.
body:
  shape: sphere
  radius: 0.0075               # [m]
  density: 1120                # [kg/m3]
  position: [0, 0, 0.1275]     # centre at t = 0: bottom 120 mm above the floor [m]
  velocity: [0, 0, 0]          # released at rest
gravity: [0, 0, -9.81]         # [m/s2]; buoyancy comes with the fluid's traction
constraint:
  type: line                   # the fall stays on the axis of the quarter domain's
  direction: [0, 0, 1]         # symmetry planes: translation along z only, no rotation
walls:
  - name: floor
    point: [0, 0, 0]
    normal: [0, 0, 1]
contact:                       # softened nylon (E about 3 GPa): the contact only ends the run
  youngs_modulus: 1.0e8        # [Pa]
  poisson_ratio: 0.4
  restitution: 0.9
  friction: 0.3
  rolling_friction: 0.0
lubrication:                   # below the fluid mesh's freezeGap (fluid/constant/couplingProperties)
  viscosity: 0.058               # the oil of E4 [Pa s]
  below_gap: 0.0045            # [m] rigidMargin + freezeGap: where the fluid mesh stops following
  min_gap: 1.0e-5              # [m]
output:
  trajectory: trajectory-E4.csv
