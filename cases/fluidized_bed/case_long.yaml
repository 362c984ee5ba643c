# Bubbling fluidized bed (paper section 3.1; Mueller et al. 2008), LONG run for
# benchmarks: as case.yaml (0.9 m/s, 3 U_mf), 3 s coupled after the 0.2 s settling
# in the DEM script (6000 windows). Output: fluid_long/ (a copy of fluid/ made by
# the setup) and dem/*_long*. README.md.
pfc_case: 1
name: fluidized_bed_long
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps [s]
  end: 3.0
transport:
  type: zmq
  timeout: 60
  connect_timeout: 600         # the DEM script settles the bed before it connects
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
    setup: ["rm -rf fluid_long && cp -r fluid fluid_long",
            "rm -rf fluid_long/constant/polyMesh fluid_long/0.* fluid_long/[1-9]* fluid_long/postProcessing",
            "blockMesh -case fluid_long"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts, --log, log_long.liggghts, --screen, screen_long.liggghts,
           --timings, pfc-liggghts-timings_long.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_long"]
    dt: 5.0e-6
    offers: [particle_state]
    needs: [particle_forces]
