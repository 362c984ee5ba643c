# The water case with 10 ms windows (six relaxation times of 1.7 ms, as
# case_implicit.yaml) and EXPLICIT coupling: beyond two relaxation times the
# explicit drag, held for a whole window, overshoots and grows from window to
# window (docs/dem-adapter.md). Kept for the guard against explicit drag beyond
# its limit; no test expects a particular outcome of it yet (README.md).
# Output: fluid_explicit_10ms/ (a copy of fluid/) and dem/*_explicit_10ms*.
pfc_case: 1
name: settling_sphere_water_explicit_10ms
time:
  window: 1.0e-2               # 10 fluid steps, 1000 DEM steps [s]
  end: 0.1
transport:
  type: zmq
  timeout: 60
  connect_timeout: 120
scheme:
  type: serial_staggered
  order: [dem, fluid]
trace:
  enabled: false
participants:
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid_explicit_10ms]
    setup: ["rm -rf fluid_explicit_10ms && cp -r fluid fluid_explicit_10ms",
            "rm -rf fluid_explicit_10ms/constant/polyMesh fluid_explicit_10ms/0.* fluid_explicit_10ms/[1-9]* fluid_explicit_10ms/postProcessing",
            "blockMesh -case fluid_explicit_10ms"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 1.0e-3
    offers: [particle_forces]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts, --log, log_explicit_10ms.liggghts, --screen, screen_explicit_10ms.liggghts,
           --timings, pfc-liggghts-timings_explicit_10ms.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_explicit_10ms"]
    dt: 1.0e-5
    offers: [particle_state]
    needs: [particle_forces]
