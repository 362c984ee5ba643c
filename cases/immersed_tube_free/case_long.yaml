# Bubbling bed with a free immersed tube (paper section 3.3.2), LONG run: as case.yaml, 0.52 s coupled (1040 windows;
# the paper's Fig. 12 spans 0.03-0.52 s).
# Starts from the settled bed that a run of case.yaml wrote (dem/settled.restart),
# so it skips the 0.3 s of settling. Output: fluid_long/ (a copy of fluid/ made by
# the setup), dem/*_long*, trajectory_long.csv. README.md.
pfc_case: 1
name: immersed_tube_free_long
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps, 10 body steps [s]
  end: 0.52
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
    args: [--script, in_settled.liggghts, --body-mesh, tube, --body-dynamics, ../body_long.yaml,
           --body-pose-file, pfc-liggghts-body_long.csv, --log, log_long.liggghts,
           --screen, screen_long.liggghts, --timings, pfc-liggghts-timings_long.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_long"]
    setup: ["test -f settled.restart || { echo 'dem/settled.restart is missing: run case.yaml first, its DEM script settles the bed and writes it' >&2; exit 1; }",
            "sed -e 's/trajectory: trajectory.csv/trajectory: trajectory_long.csv/' -e 's/density: 1000 /density: 1000 /' ../body.yaml > ../body_long.yaml",
            "rm -rf post_long bed_long.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state, body_kinematics]
    needs: [particle_forces, body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_long]
    setup: ["rm -rf fluid_long && mkdir fluid_long && cp -rL fluid/0 fluid/constant fluid/system fluid_long/",
            "rm -rf fluid_long/constant/polyMesh",
            "mesh/make_blockmesh.py --out fluid_long/system/blockMeshDict",
            "blockMesh -case fluid_long",
            "checkMesh -case fluid_long"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
