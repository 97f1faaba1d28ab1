# A small box, the one all four laws are certified on
# (models/gains/small_box.yaml): a two-hundredth of paper_auv.yaml's
# half-widths (+-0.025 % on mass and inertia, +-0.1 % on the hydrodynamic
# derivatives, speed 1.4995-1.5005 m/s, curvature up to 0.0006 1/m) and a
# hundredth of the simulation's measurement-error bounds. Gathering's
# initial offset is 12 m along and 4 m across its slot (outside the 1.5 m
# handover set; with small_box.yaml's gathering gains 16 m along or 6 m
# across no longer certify, docs/design.md).
coefficients:
  m: 0.00025
  Iz: 0.00025
  X_udot: 0.001
  Y_vdot: 0.001
  N_rdot: 0.001
  X_uu: 0.001
  X_vv: 0.001
  Y_uv: 0.001
  Y_r: 0.001
  Y_vv: 0.001
  N_uv: 0.001
  N_vv: 0.001
  N_ur: 0.001
speed: [1.4995, 1.5005]    # m/s, nominal speed range u_d
curvature: 0.0006         # 1/m, a two-hundredth of the paper's bound
leader_curvature: 0      # 1/m, formation is kept on straight lanes (turns are gathering)
measurement:             # a hundredth of the simulation's bounds (docs/control.md)
  s1: 0.0005
  y1: 0.0005
  psi: 5e-05
  du: 0.0001
  dr: 2e-05
  distance: 0.0002
  bearing: 3e-05
gathering:               # initial offset from the slot, m (the follower on the leader's course, at its speed)
  along: 12
  across: 4
avoidance_geometry: [0.3, 0.8]   # -d(s)/d(u_f - u_l): cos of the line of sight to the leader (0.51 at the slot)
