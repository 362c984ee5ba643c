# Body-wall impact (rigidbody_service alone): Chung & Ooi test 2, a sphere
# dropped on a rigid plane, restitution 0.5. The body is the run's only participant;
# it offers its kinematics to nobody. README.md: the runs and references.
pfc_case: 1
name: body_wall_impact
time:
  window: 1.0e-4               # [s]; the body takes contact steps of t_c/100 inside
  end: 2.0e-3
scheme:
  type: serial_staggered
trace:
  enabled: false
participants:
  - name: body
    role: body
    executable: ${pfc_bin}/pfc-rigidbody
    args: [--input, body_e05.yaml]
    dt: 1.0e-4
    offers: [body_kinematics]
