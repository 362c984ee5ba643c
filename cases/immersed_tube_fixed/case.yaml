# Bubbling bed with a fixed immersed tube (paper section 3.3.1): 20,000 spheres of
# 1.2 mm in an 88 x 10 x 200 mm pseudo-2D bed, a tube of D = 24 mm across the depth
# 60 mm above the distributor, air at 0.9 m/s. pfcFluidFoam (OpenFOAM, body-fitted
# O-grid around the tube) + pfc-liggghts (LIGGGHTS, the tube a wall mesh). SHORT run
# (test and smoke run): 0.3 s of settling in the DEM script, then 0.1 s coupled
# (200 windows). README.md.
pfc_case: 1
name: immersed_tube_fixed
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps [s]
  end: 0.1
transport:
  type: zmq
  timeout: 60
  connect_timeout: 900         # the DEM script settles the bed before it connects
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
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing",
            "mesh/make_blockmesh.py --out fluid/system/blockMeshDict",
            "blockMesh -case fluid",
            "checkMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]   # the tube's traction: monitors only, nobody needs it
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts]
    working_directory: dem
    setup: ["rm -rf post bed.txt", "./make_tube_stl.py"]
    dt: 5.0e-6
    offers: [particle_state]
    needs: [particle_forces]
