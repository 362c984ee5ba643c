# A fixed cube among packed particles: pfcFluidFoam's model A around a resolved
# body (the cube's patch, 0.5 mm boundary-layer cells) with the gaussian void
# fraction, fed by LIGGGHTS' packing around the DEM's wall mesh of the same cube
# (dem/cube.stl, checked against the patch: body { wallMesh }). README.md.
pfc_case: 1
name: body_in_bed
time:
  window: 5.0e-3               # 20 fluid steps, 500 DEM steps [s]
  end: 0.02
transport:
  type: zmq
  timeout: 120
  connect_timeout: 300         # the DEM packs the particles before it connects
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
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing", "blockMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 2.5e-4
    offers: [particle_forces, body_traction]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts]
    working_directory: dem
    dt: 1.0e-5
    offers: [particle_state]
    needs: [particle_forces]
