# A cube moving down at constant speed through a viscous fluid at rest, on the
# moving mesh of pfcFluidFoam (motion solver pfcBodyStretch), a quarter of the
# domain with two symmetry planes. The body participant is a prescribed motion
# written in tests/solvers/test_body_prescribed_motion.cpp (the test binary
# plays it), until rigidbody_service can be used here. README.md.
pfc_case: 1
name: body_prescribed_motion
time:
  window: 5.0e-3               # 20 fluid steps [s]
  end: 0.3
transport:
  type: zmq
  timeout: 60
  connect_timeout: 120
scheme:
  type: serial_staggered
  order: [body, fluid]         # the body sends its pose at the window's end, the fluid follows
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
    offers: [body_traction]
    needs: [body_kinematics]
  - name: body
    role: body
    executable: ${pfc_bin}/pfc_solver_tests
    args: [--gtest_also_run_disabled_tests, --gtest_filter=PrescribedBody.DISABLED_SendsPoseOfConstantVelocity]
    env: ["PFC_TEST_BODY_CENTRE=0 0 0.03", "PFC_TEST_BODY_VELOCITY=0 0 -0.01"]
    dt: 5.0e-3
    offers: [body_kinematics]
    needs: [body_traction]
