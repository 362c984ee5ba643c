# Bubbling bed with a free immersed tube (paper section 3.3.2), a HEAVY tube: density 3000 kg/m3,
# three times the particles' (the fluidized bed's is about 570): it sinks. 0.2 s coupled.
# As case_heavy.yaml, but with the tube in pfc-rigidbody, coupled to the DEM once per
# window (explicitly): the comparison for the DEM-hosted tube (README.md).
# Starts from the settled bed that a run of case.yaml wrote (dem/settled.restart),
# so it skips the 0.3 s of settling. Output: fluid_heavy_explicit/ (a copy of fluid/ made by
# the setup), dem/*_heavy_explicit*, trajectory_heavy_explicit.csv. README.md.
pfc_case: 1
name: immersed_tube_free_heavy_explicit
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps, 5 body steps [s]
  end: 0.2
transport:
  type: zmq
  timeout: 60
  connect_timeout: 300
scheme:
  type: serial_staggered
  order: [body, dem, fluid]    # as case.yaml
trace:
  enabled: false
participants:
  - name: body
    role: body
    executable: ${pfc_bin}/pfc-rigidbody
    args: [--input, body_heavy_explicit.yaml]
    setup: ["sed -e 's/trajectory: trajectory.csv/trajectory: trajectory_heavy_explicit.csv/' -e 's/density: 1000 /density: 3000 /' body.yaml > body_heavy_explicit.yaml"]
    dt: 1.0e-4
    offers: [body_kinematics]
    needs: [body_traction, contact_forces]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in_settled.liggghts, --body-mesh, tube, --log, log_heavy_explicit.liggghts,
           --screen, screen_heavy_explicit.liggghts, --timings, pfc-liggghts-timings_heavy_explicit.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_heavy_explicit"]
    setup: ["test -f settled.restart || { echo 'dem/settled.restart is missing: run case.yaml first, its DEM script settles the bed and writes it' >&2; exit 1; }",
            "rm -rf post_heavy_explicit bed_heavy_explicit.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state, contact_forces]
    needs: [particle_forces, body_kinematics]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_heavy_explicit]
    setup: ["rm -rf fluid_heavy_explicit && mkdir fluid_heavy_explicit && cp -rL fluid/0 fluid/constant fluid/system fluid_heavy_explicit/",
            "rm -rf fluid_heavy_explicit/constant/polyMesh",
            "mesh/make_blockmesh.py --out fluid_heavy_explicit/system/blockMeshDict",
            "blockMesh -case fluid_heavy_explicit",
            "checkMesh -case fluid_heavy_explicit"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
