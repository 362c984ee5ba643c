# Bubbling fluidized bed (paper section 3.1; Mueller et al. 2008) at U = 0.6 m/s
# (2 U_mf), where the measured time-averaged void fraction profiles of
# reference/mueller-0.6ms/ apply: as case.yaml with the inlet at
# 0.6 m/s, 3 s coupled after the 0.2 s settling (6000 windows). Output: fluid_0.6/
# (a copy of fluid/ made by the setup, inlet set to 0.6 m/s) and dem/*_0.6*.
# `./check case_0.6.yaml` averages the void fraction after start-up. README.md.
pfc_case: 1
name: fluidized_bed_0.6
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
    args: [-case, fluid_0.6]
    setup: ["rm -rf fluid_0.6 && cp -r fluid fluid_0.6",
            "rm -rf fluid_0.6/constant/polyMesh fluid_0.6/0.* fluid_0.6/[1-9]* fluid_0.6/postProcessing",
            "sed -i 's/uniform (0 0 0.9)/uniform (0 0 0.6)/' fluid_0.6/0/U && grep -q 'uniform (0 0 0.6)' fluid_0.6/0/U",
            "blockMesh -case fluid_0.6"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts, --log, log_0.6.liggghts, --screen, screen_0.6.liggghts,
           --timings, pfc-liggghts-timings_0.6.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_0.6"]
    dt: 5.0e-6
    offers: [particle_state]
    needs: [particle_forces]
