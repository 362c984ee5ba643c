# Bubbling bed with a free immersed tube (paper section 3.3.2), a LIGHT tube: density 100 kg/m3, a
# sixth of the fluidized bed's: it rises to the bed's surface. 0.2 s coupled.
# Starts from the settled bed that a run of case.yaml wrote (dem/settled.restart),
# so it skips the 0.3 s of settling. Output: fluid_light/ (a copy of fluid/ made by
# the setup), dem/*_light*, trajectory_light.csv. README.md.
pfc_case: 1
name: immersed_tube_free_light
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
    args: [--script, in_settled.liggghts, --body-mesh, tube, --body-dynamics, ../body_light.yaml,
           --body-pose-file, pfc-liggghts-body_light.csv, --log, log_light.liggghts,
           --screen, screen_light.liggghts, --timings, pfc-liggghts-timings_light.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_light"]
    setup: ["test -f settled.restart || { echo 'dem/settled.restart is missing: run case.yaml first, its DEM script settles the bed and writes it' >&2; exit 1; }",
            "sed -e 's/trajectory: trajectory.csv/trajectory: trajectory_light.csv/' -e 's/density: 1000 /density: 100 /' ../body.yaml > ../body_light.yaml",
            "rm -rf post_light bed_light.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state, body_kinematics]
    needs: [particle_forces, body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_light]
    setup: ["rm -rf fluid_light && mkdir fluid_light && cp -rL fluid/0 fluid/constant fluid/system fluid_light/",
            "rm -rf fluid_light/constant/polyMesh",
            "mesh/make_blockmesh.py --out fluid_light/system/blockMeshDict",
            "blockMesh -case fluid_light",
            "checkMesh -case fluid_light"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
