# Bubbling bed with a fixed immersed tube (paper section 3.3.1), LONG run: as
# case.yaml, 0.3 s coupled (600 windows; the paper's Fig. 11 spans 0.07-0.28 s),
# starting from the settled bed that a run of case.yaml wrote (dem/settled.restart),
# so it skips the 0.3 s of settling. Output: fluid_long/ (a copy of fluid/ made by
# the setup) and dem/*_long*. README.md.
pfc_case: 1
name: immersed_tube_fixed_long
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps [s]
  end: 0.3
transport:
  type: zmq
  timeout: 60
  connect_timeout: 300
scheme:
  type: serial_staggered
  order: [dem, fluid]          # DEM moves with last window's forces, then the fluid answers
trace:
  enabled: false
participants:
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_long]
    setup: ["rm -rf fluid_long && mkdir fluid_long && cp -r fluid/0 fluid/constant fluid/system fluid_long/",
            "rm -rf fluid_long/constant/polyMesh",
            "mesh/make_blockmesh.py --out fluid_long/system/blockMeshDict",
            "blockMesh -case fluid_long",
            "checkMesh -case fluid_long"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]   # the tube's traction: monitors only, nobody needs it
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in_settled.liggghts, --log, log_long.liggghts, --screen, screen_long.liggghts,
           --timings, pfc-liggghts-timings_long.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_long"]
    setup: ["test -f settled.restart || { echo 'dem/settled.restart is missing: run case.yaml first, its DEM script settles the bed and writes it' >&2; exit 1; }",
            "rm -rf post_long bed_long.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state]
    needs: [particle_forces]
