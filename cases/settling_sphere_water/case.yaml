# One 100 um sphere (rho_p 3000 kg/m3) settling in water (rho_f 1000 kg/m3,
# mu 1e-3 Pa s): the fluid's density is a third of the particle's, so the
# buoyancy is half the net weight's size. Explicit coupling, 1 ms windows
# (0.6 relaxation times); terminal velocity against Stokes' law (README.md).
# pfcFluidFoam (OpenFOAM) + pfc-liggghts (LIGGGHTS).
pfc_case: 1
name: settling_sphere_water
time:
  window: 1.0e-3               # one fluid step, 100 DEM steps [s]
  end: 0.05                    # 30 relaxation times
transport:
  type: zmq
  timeout: 60
  connect_timeout: 120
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
