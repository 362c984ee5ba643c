# One sphere settling in a fluid at rest: pfc-liggghts (LIGGGHTS, the user's
# script in.liggghts) coupled to the test fluid pfc-stokes-fluid (Stokes drag +
# buoyancy). The sphere reaches v_t = (rho_p - rho_f) g d^2 / (18 mu) = 0.16296 m/s;
# README.md has the physics. Format: docs/case-file.md. Units SI.
pfc_case: 1
name: dem_stokes_settling

time:
  window: 1.0e-3               # coupling window [s]
  end: 0.15                    # 9 Stokes relaxation times (tau = 16.7 ms)

transport:
  type: zmq
  zmq_protocol: ipc
  timeout: 30
  connect_timeout: 60

scheme:
  type: serial_staggered
  order: [dem, fluid]          # DEM first: it uses the forces of the previous window

trace:
  enabled: true
  file: trace.h5

participants:
  - name: dem
    role: dem
    executable: ${pfc_bin}/pfc-liggghts
    args: [--script, in.liggghts, --coupling, explicit, --log, log.liggghts]
    dt: 1.0e-5                 # = timestep in in.liggghts: 100 DEM steps per window
    offers: [particle_state]
    needs: [particle_forces]
  - name: fluid
    role: fluid
    executable: ${pfc_bin}/pfc-stokes-fluid
    args: [--rho, "10", --mu, "1.0e-4", --gravity, "0,0,-9.81", --coupling, explicit]
    dt: 1.0e-3
    offers: [particle_forces]
    needs: [particle_state]
