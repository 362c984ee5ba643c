# Short E4 run for the tests: medium mesh, the first 0.12 s against the measured curve.
# Resolved sphere sedimentation, ten Cate et al. 2002 experiment E4 (README.md):
# pfc-rigidbody (the sphere, Newton-Euler) + pfcFluidFoam (OpenFOAM, body-fitted
# mesh moving with the sphere), mesh level medium. Check: cases/sphere_sedimentation/check case-short.yaml
pfc_case: 1
name: sphere_sedimentation_E4_short
time:
  window: 2.0e-3               # one fluid step [s]; Courant < 0.35 on the fine mesh at 0.13 m/s
  end: 0.12
transport:
  type: zmq
  timeout: 120
  connect_timeout: 120
scheme:
  type: serial_staggered
  order: [body, fluid]         # the body moves with last window's traction, then the fluid answers
trace:
  enabled: false
participants:
  - name: body
    role: body
    executable: ${pfc_bin}/pfc-rigidbody
    args: [--input, body-E4.yaml]
    dt: 1.0e-4
    offers: [body_kinematics]
    needs: [body_traction]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfcFluidFoam
    args: [-case, fluid]
    setup: ["rm -rf fluid/constant/polyMesh fluid/0.* fluid/[1-9]* fluid/postProcessing",
            "cp fluid/constant/transportProperties.E4 fluid/constant/transportProperties",
            "mesh/make_blockmesh.py --level medium",
            "blockMesh -case fluid",
            "checkMesh -case fluid"]
    env: ["WM_PROJECT_DIR=/usr/share/openfoam"]
    dt: 2.0e-3
    offers: [body_traction]
    needs: [body_kinematics]
