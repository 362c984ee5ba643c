# Bubbling fluidized bed (paper section 3.1; Mueller et al. 2008): 9240 spheres of
# 1.2 mm in a 44 x 10 x 120 mm pseudo-2D bed, air at 0.9 m/s (3 U_mf), Beetstra drag.
# pfcFluidFoam (OpenFOAM) + pfc-liggghts (LIGGGHTS). SHORT run (test and smoke run):
# 0.2 s of settling in the DEM script, then 0.6 s coupled (1200 windows). README.md.
pfc_case: 1
name: fluidized_bed
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps [s]
  end: 0.6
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
    args: [-case, fluid]
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing", "blockMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts]
    working_directory: dem
    dt: 5.0e-6
    offers: [particle_state]
    needs: [particle_forces]
