# Ergun packed bed: 10,000 spheres of 1 mm in a 24 mm square column, gas rho 10,
# mu 1.5e-3; inlet velocity ramped 0.002 -> 0.02 m/s (U_mf about 0.014). The
# pressure drop follows Ergun below U_mf and the bed weight above (README.md).
pfc_case: 1
name: ergun_bed
time:
  window: 1.0e-3
  end: 0.35
transport:
  type: zmq
  timeout: 120
  connect_timeout: 600          # the DEM inserts and settles the bed before it connects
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
    dt: 1.0e-3
    offers: [particle_forces]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts]
    working_directory: dem
    dt: 1.0e-5
    offers: [particle_state]
    needs: [particle_forces]
