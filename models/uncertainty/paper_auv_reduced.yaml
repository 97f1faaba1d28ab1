# A reduced box, the one the path-following law is certified on
# (models/gains/reduced_box.yaml): a twentieth of paper_auv.yaml's
# half-widths (+-0.25 % on mass and inertia, +-1 % on the hydrodynamic
# derivatives, speed 1.495-1.505 m/s, curvature up to 0.006 1/m), and a
# tenth of the simulation's measurement-error bounds. Its gathering offset
# (60 m, 40 m) is beyond where gathering's model holds: refused.
# On the full example box no law certifies yet (docs/design.md).
coefficients:
  m: 0.0025
  Iz: 0.0025
  X_udot: 0.01
  Y_vdot: 0.01
  N_rdot: 0.01
  X_uu: 0.01
  X_vv: 0.01
  Y_uv: 0.01
  Y_r: 0.01
  Y_vv: 0.01
  N_uv: 0.01
  N_vv: 0.01
  N_ur: 0.01
speed: [1.495, 1.505]    # m/s, nominal speed range u_d
curvature: 0.006         # 1/m, a twentieth of the paper's bound
leader_curvature: 0      # 1/m, formation is kept on straight lanes (turns are gathering)
measurement:             # a tenth of the simulation's bounds (docs/control.md)
  s1: 0.005
  y1: 0.005
  psi: 0.0005
  du: 0.001
  dr: 0.0002
  distance: 0.002
  bearing: 0.0003
gathering:               # initial offset from the slot, m
  along: 60
  across: 40
avoidance_geometry: [0.3, 0.8]   # -d(s)/d(u_f - u_l): cos of the line of sight to the leader (0.51 at the slot)
