# Bubbling fluidized bed, WIDE: the bed of cases/immersed_tube_free without its tube, the
# reference for the pressure drop there. As case.yaml (0.9 m/s), but 88 mm wide with
# 20,000 particles (24 x 3 x 30 cells, 3.67 x 3.33 x 4 mm) and the tube case's
# `gaussian` void fraction (bandwidth 1.5 mm); 1 s coupled after the settling. The setups
# write fluid_wide/ (a copy of fluid/) and dem/in_wide.liggghts (a copy of in.liggghts)
# with those changes. Output: fluid_wide/, dem/*_wide*. README.md.
pfc_case: 1
name: fluidized_bed_wide
time:
  window: 5.0e-4               # one fluid step, 100 DEM steps [s]
  end: 1.0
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
    args: [-case, fluid_wide]
    setup: ["rm -rf fluid_wide && cp -r fluid fluid_wide",
            "rm -rf fluid_wide/constant/polyMesh fluid_wide/0.* fluid_wide/[1-9]* fluid_wide/postProcessing",
            "sed -i -e 's/0\\.044/0.088/g' -e 's/(12 3 30)/(24 3 30)/' fluid_wide/system/blockMeshDict && grep -q '(24 3 30)' fluid_wide/system/blockMeshDict",
            "sed -i -e 's/^voidFractionModel .*/voidFractionModel   gaussian;\\ngaussianBandwidth   0.0015;/' fluid_wide/constant/couplingProperties && grep -q '^gaussianBandwidth' fluid_wide/constant/couplingProperties",
            "blockMesh -case fluid_wide"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-4
    offers: [particle_forces]
    needs: [particle_state]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in_wide.liggghts, --log, log_wide.liggghts, --screen, screen_wide.liggghts,
           --timings, pfc-liggghts-timings_wide.csv]
    working_directory: dem
    env: ["PFC_DEM_TAG=_wide"]
    setup: ["sed -e 's/0\\.0434/0.0874/g' -e 's/0\\.044/0.088/g' -e 's/9240/20000/g' in.liggghts > in_wide.liggghts && grep -q 'particles_in_region 20000' in_wide.liggghts"]
    dt: 5.0e-6
    offers: [particle_state]
    needs: [particle_forces]
