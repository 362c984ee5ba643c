# A coupled run of the three test participants (test_participants/): they
# exchange known arrays every window, and each checks bitwise what it receives.
# Format: docs/case-file.md. Units SI.
pfc_case: 1                    # case file format version
name: dummy_exchange

time:
  window: 1.0e-3               # coupling window [s]
  end: 0.1                     # end time [s]; a whole number of windows

transport:
  type: zmq                    # zmq | mpi
  zmq_protocol: ipc            # ipc (one host) | tcp (several hosts)
  timeout: 20                  # [s] longest a connected participant may stay silent
  connect_timeout: 30          # [s] longest wait for all participants to connect

scheme:
  type: serial_staggered       # participants advance one after another within a window
  order: [dem, body, fluid]

trace:
  enabled: true
  file: trace.h5               # relative to this folder

participants:
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfc-dummy
    args: [--elements, "100000"]
    dt: 1.0e-3
    offers: [particle_forces, body_traction]
    needs: [particle_state, body_kinematics]
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-dummy
    args: [--elements, "100000"]
    dt: 1.0e-5                 # 100 DEM substeps per window
    offers: [particle_state, contact_forces]
    needs: [particle_forces, body_kinematics]
  - name: body
    role: body
    executable: ${pfc_bin}/pfc-dummy
    args: [--elements, "100000"]
    dt: 1.0e-4
    offers: [body_kinematics]
    needs: [body_traction, contact_forces]
