# Two plane channels fed through one distributor plate (pfcDistributorPressure),
# their outlets at different pressures: the plate shares the flow between them
# as its law and Poiseuille's say. README.md.
pfc_case: 1
name: distributor_split
time:
  window: 0.05                 # 10 fluid steps [s]
  end: 0.3
transport:
  type: zmq
  timeout: 60
  connect_timeout: 120
scheme:
  type: serial_staggered
  order: [fluid]
trace:
  enabled: false
participants:
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid]
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing", "blockMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 5.0e-3
    offers: []
    needs: []
