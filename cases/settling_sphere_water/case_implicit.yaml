# The water case of case.yaml with windows of 10 ms, six times the particle's
# relaxation time (1.7 ms), and implicit coupling: LIGGGHTS applies the drag
# Ksl (uf - v) with the particle's current velocity at every DEM step, so the
# window may exceed the relaxation time (explicit coupling is unstable beyond
# two: case_explicit_10ms.yaml). The fluid takes 10 steps of 1 ms per window.
# Output: fluid_implicit/ (a copy of fluid/ made by the setup, coupling set to
# implicit) and dem/*_implicit*. README.md.
pfc_case: 1
name: settling_sphere_water_implicit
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
    args: [-case, fluid_implicit]
    setup: ["rm -rf fluid_implicit && cp -r fluid fluid_implicit",
            "rm -rf fluid_implicit/constant/polyMesh fluid_implicit/0.* fluid_implicit/[1-9]* fluid_implicit/postProcessing",
            "sed -i 's/^coupling .*$/coupling implicit;/' fluid_implicit/constant/couplingProperties && grep -q '^coupling implicit;' fluid_implicit/constant/couplingProperties",
            "blockMesh -case fluid_implicit"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 1.0e-3
    offers: [particle_forces, particle_drag_implicit]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in_implicit.liggghts, --coupling, implicit, --log, log_implicit.liggghts,
           --screen, screen_implicit.liggghts, --timings, pfc-liggghts-timings_implicit.csv]
    working_directory: dem
    setup: ["sed 's|couple/cfd/force$|couple/cfd/force/implicit|' in.liggghts > in_implicit.liggghts && grep -q 'couple/cfd/force/implicit$' in_implicit.liggghts"]
    env: ["PFC_DEM_TAG=_implicit"]
    dt: 1.0e-5
    offers: [particle_state]
    needs: [particle_forces, particle_drag_implicit]
