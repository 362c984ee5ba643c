# Darcy flow past a fixed tube in a packed bed that does not move (README.md): the
# bed and tube of cases/immersed_tube_fixed on its mesh refined twice in the x-z
# plane, the particles on a lattice held in place (no time integration in the DEM
# script), air at 0.0125 m/s (particle Reynolds number 1). pfcFluidFoam +
# pfc-liggghts; check compares the gas's force on the tube with potential flow past
# a cylinder between two walls. 40 windows of 5e-4 s (about 20 s).
pfc_case: 1
name: tube_packed_bed
time:
  window: 5.0e-4
  end: 0.02
transport:
  type: zmq
  timeout: 60
scheme:
  type: serial_staggered
  order: [dem, fluid]
trace:
  enabled: false
participants:
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid]
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing",
            "mesh/make_blockmesh.py --refine 2 --out fluid/system/blockMeshDict",
            "blockMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts]
    working_directory: dem
    setup: ["rm -f bed.txt log.liggghts"]
    dt: 5.0e-4
    offers: [particle_state]
    needs: [particle_forces]
