# The settling sphere in water with a coupling window of six particle relaxation
# times: explicit drag is unstable there, and pfcFluidFoam stops the run before
# the first window's forces are sent (README.md). pfcFluidFoam + pfc-liggghts.
pfc_case: 1
name: stability_explicit_drag
time:
  window: 1.0e-2               # 6 tau_p (tau_p = rho_p d^2 / (18 mu) = 1.67 ms); 1000 DEM steps
  end: 0.2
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
    args: [-case, fluid]
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing", "blockMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 1.0e-2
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
