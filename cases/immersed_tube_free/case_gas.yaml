# The free tube of the immersed-tube bed without particles: pfc-rigidbody (the tube)
# + pfcFluidFoam (air at 0.9 m/s from the distributor, the body-fitted mesh moving
# with the tube), no DEM. The tube falls almost freely (air is 830 times lighter),
# hits the distributor and bounces: a test of the moving mesh, its freeze near the
# walls and the body's wall contact, in 0.15 s (300 windows). README.md.
pfc_case: 1
name: immersed_tube_free_gas
time:
  window: 5.0e-4               # one fluid step [s], as the bed with particles
  end: 0.15
transport:
  type: zmq
  timeout: 60
  connect_timeout: 120
scheme:
  type: serial_staggered
  order: [body, fluid]         # the body moves with last window's traction, then the fluid answers
trace:
  enabled: false
participants:
  - name: body
    role: body
    executable: ${pfc_bin}/pfc-rigidbody
    args: [--input, body_gas.yaml]
    setup: ["sed 's/trajectory: trajectory.csv/trajectory: trajectory_gas.csv/' body.yaml > body_gas.yaml"]
    dt: 1.0e-4
    offers: [body_kinematics]
    needs: [body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_gas]
    setup: ["rm -rf fluid_gas && mkdir fluid_gas && cp -rL fluid/0 fluid/constant fluid/system fluid_gas/",
            "rm -rf fluid_gas/constant/polyMesh",
            "sed -i 's/^particles .*/particles           false;       \\/\\/ no DEM: the gas and the tube only/' fluid_gas/constant/couplingProperties",
            "mesh/make_blockmesh.py --out fluid_gas/system/blockMeshDict",
            "blockMesh -case fluid_gas",
            "checkMesh -case fluid_gas"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [body_traction]
    needs: [body_kinematics]
