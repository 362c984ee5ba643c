# The free tube of the immersed-tube bed without particles, thrown sideways: as
# case_gas.yaml, with the tube starting at 0.6 m/s towards the right wall. It hits
# the right wall, the distributor, the left wall and the distributor again in
# 0.3 s (600 windows): a test of the mesh squeezed and held at the side walls as
# at the distributor, and of the bounces between the walls. README.md.
pfc_case: 1
name: immersed_tube_free_gas_walls
time:
  window: 5.0e-4               # one fluid step [s], as the bed with particles
  end: 0.3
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
    args: [--input, body_gas_walls.yaml]
    setup: ["sed -e 's/trajectory: trajectory.csv/trajectory: trajectory_gas_walls.csv/' -e 's/^  velocity: .*/  velocity: [0.6, 0, 0]/' body.yaml > body_gas_walls.yaml"]
    dt: 1.0e-4
    offers: [body_kinematics]
    needs: [body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_gas_walls]
    setup: ["rm -rf fluid_gas_walls && mkdir fluid_gas_walls && cp -rL fluid/0 fluid/constant fluid/system fluid_gas_walls/",
            "rm -rf fluid_gas_walls/constant/polyMesh",
            "sed -i 's/^particles .*/particles           false;       \\/\\/ no DEM: the gas and the tube only/' fluid_gas_walls/constant/couplingProperties",
            "mesh/make_blockmesh.py --out fluid_gas_walls/system/blockMeshDict",
            "blockMesh -case fluid_gas_walls",
            "checkMesh -case fluid_gas_walls"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [body_traction]
    needs: [body_kinematics]
