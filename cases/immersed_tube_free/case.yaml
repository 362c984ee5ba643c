# Bubbling bed with a free immersed tube (paper section 3.3.2): as
# cases/immersed_tube_fixed (20,000 spheres of 1.2 mm, 88 x 10 x 200 mm, air at
# 0.9 m/s), the tube of D = 24 mm free to move in the x-z plane and turn about its
# axis, of the particles' density. pfc-liggghts (the particles, and the tube:
# --body-dynamics integrates it with the rigidbody library, sub-cycled with the
# DEM, and moves its wall mesh) + pfcFluidFoam (the body-fitted mesh moving with
# the tube). case_explicit.yaml: the same with the tube in pfc-rigidbody. SHORT run
# (test and smoke run): 0.3 s of settling in the DEM script with the tube at rest,
# then 0.1 s coupled (200 windows). README.md.
pfc_case: 1
name: immersed_tube_free
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps, 10 body steps [s]
  end: 0.1
transport:
  type: zmq
  timeout: 60
  connect_timeout: 900         # the DEM script settles the bed before it connects
scheme:
  type: serial_staggered
  order: [dem, fluid]          # the DEM moves the particles and the tube (with the
                               # fluid's forces of the window before), then the fluid answers
trace:
  enabled: false
participants:
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts, --body-mesh, tube, --body-dynamics, ../body.yaml]
    working_directory: dem
    setup: ["rm -rf post bed.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state, body_kinematics]
    needs: [particle_forces, body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid]
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing",
            "mesh/make_blockmesh.py --out fluid/system/blockMeshDict",
            "blockMesh -case fluid",
            "checkMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
