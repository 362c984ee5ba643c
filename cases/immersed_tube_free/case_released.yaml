# Bubbling bed with a free immersed tube, RELEASED into the bubbling bed: as case_long.yaml, but the tube is held
# where it starts (body_released.yaml: constraint.release_time 0.5) while the gas fluidizes the bed and its start-up
# slug passes, then it is free for 1.02 s, twice the span of the paper's Fig. 12 (3040 windows in all).
# Starts from the settled bed that a run of case.yaml wrote (dem/settled.restart).
# Output: fluid_released/ (a copy of fluid/ made by the setup), dem/*_released*,
# trajectory_released.csv. README.md.
pfc_case: 1
name: immersed_tube_free_released
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps, 10 body steps [s]
  end: 1.52
transport:
  type: zmq
  timeout: 60
  connect_timeout: 300
scheme:
  type: serial_staggered
  order: [dem, fluid]          # as case.yaml
trace:
  enabled: false
participants:
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in_settled.liggghts, --body-mesh, tube, --body-dynamics, ../body_released.yaml,
           --body-pose-file, pfc-liggghts-body_released.csv, --log, log_released.liggghts,
           --screen, screen_released.liggghts, --timings, pfc-liggghts-timings_released.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_released"]
    setup: ["test -f settled.restart || { echo 'dem/settled.restart is missing: run case.yaml first, its DEM script settles the bed and writes it' >&2; exit 1; }",
            "sed -e 's/trajectory: trajectory.csv/trajectory: trajectory_released.csv/' -e 's/^  type: planar .*/&\\n  release_time: 0.5            # [s] held at rest while the gas fluidizes the bed/' ../body.yaml > ../body_released.yaml",
            "rm -rf post_released bed_released.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state, body_kinematics]
    needs: [particle_forces, body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_released]
    setup: ["rm -rf fluid_released && mkdir fluid_released && cp -rL fluid/0 fluid/constant fluid/system fluid_released/",
            "rm -rf fluid_released/constant/polyMesh",
            "mesh/make_blockmesh.py --out fluid_released/system/blockMeshDict",
            "blockMesh -case fluid_released",
            "checkMesh -case fluid_released"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
