# Bubbling bed with a free immersed tube, as case_long.yaml (0.52 s) but blown
# through a distributor plate (pfcDistributorPressure) instead of a uniform 0.9 m/s:
# the plate's pressure drop is 30% of the bed's weight per area (50 m2/s2 = 60 Pa
# at 0.9 m/s; the bed: 168 m2/s2), so a blocked patch of it passes less gas.
# Starts from the settled bed that a run of case.yaml wrote (dem/settled.restart),
# so it skips the 0.3 s of settling. Output: fluid_plate/ (a copy of fluid/ made by
# the setup), dem/*_plate*, trajectory_plate.csv. README.md.
pfc_case: 1
name: immersed_tube_free_plate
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
    args: [--script, in_settled.liggghts, --body-mesh, tube, --body-dynamics, ../body_plate.yaml,
           --body-pose-file, pfc-liggghts-body_plate.csv, --log, log_plate.liggghts,
           --screen, screen_plate.liggghts, --timings, pfc-liggghts-timings_plate.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_plate"]
    setup: ["test -f settled.restart || { echo 'dem/settled.restart is missing: run case.yaml first, its DEM script settles the bed and writes it' >&2; exit 1; }",
            "sed -e 's/trajectory: trajectory.csv/trajectory: trajectory_plate.csv/' -e 's/density: 1000 /density: 1000 /' ../body.yaml > ../body_plate.yaml",
            "rm -rf post_plate bed_plate.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state, body_kinematics]
    needs: [particle_forces, body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_plate]
    setup: ["rm -rf fluid_plate && mkdir fluid_plate && cp -rL fluid/0 fluid/constant fluid/system fluid_plate/",
            "rm -rf fluid_plate/constant/polyMesh",
            "mesh/make_blockmesh.py --out fluid_plate/system/blockMeshDict",
            "blockMesh -case fluid_plate",
            "checkMesh -case fluid_plate",
            "sed -i 's/^    inlet .*/    inlet     { type pfcDistributorPressure; meanVelocity 0.9; pressureDrop 50; value uniform 0; }/' fluid_plate/0/p",
            "sed -i 's/nCorrectors *[0-9]*;/nCorrectors 6;     \\/\\/ with the plate: 2 run away at 0.169 s (README.md)/' fluid_plate/system/fvSolution"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
