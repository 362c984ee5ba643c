# Bubbling bed with a free immersed tube (paper section 3.3.2), a HEAVY tube: density 3000 kg/m3,
# three times the particles' (the fluidized bed's is about 570): it sinks. 0.2 s coupled.
# Starts from the settled bed that a run of case.yaml wrote (dem/settled.restart),
# so it skips the 0.3 s of settling. Output: fluid_heavy/ (a copy of fluid/ made by
# the setup), dem/*_heavy*, trajectory_heavy.csv. README.md.
pfc_case: 1
name: immersed_tube_free_heavy
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps, 10 body steps [s]
  end: 0.2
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
    args: [--script, in_settled.liggghts, --body-mesh, tube, --body-dynamics, ../body_heavy.yaml, --body-chunk-steps, 2,
           --body-pose-file, pfc-liggghts-body_heavy.csv, --log, log_heavy.liggghts,
           --screen, screen_heavy.liggghts, --timings, pfc-liggghts-timings_heavy.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_heavy"]
    setup: ["test -f settled.restart || { echo 'dem/settled.restart is missing: run case.yaml first, its DEM script settles the bed and writes it' >&2; exit 1; }",
            "sed -e 's/trajectory: trajectory.csv/trajectory: trajectory_heavy.csv/' -e 's/density: 1000 /density: 3000 /' ../body.yaml > ../body_heavy.yaml",
            "rm -rf post_heavy bed_heavy.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state, body_kinematics]
    needs: [particle_forces, body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_heavy]
    setup: ["rm -rf fluid_heavy && mkdir fluid_heavy && cp -rL fluid/0 fluid/constant fluid/system fluid_heavy/",
            "rm -rf fluid_heavy/constant/polyMesh",
            "mesh/make_blockmesh.py --out fluid_heavy/system/blockMeshDict",
            "blockMesh -case fluid_heavy",
            "checkMesh -case fluid_heavy"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
