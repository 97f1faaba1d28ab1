# A reduced box: a tenth of paper_auv.yaml's half-widths (+-0.5 % on mass and
# inertia, +-2 % on the hydrodynamic derivatives), curvature up to 0.012 1/m,
# a quarter of the simulation's measurement-error bounds, and side-slip
# bounds a tenth of paper_auv.yaml's. The path-following law is certified on
# it (models/gains/synthesized_reduced.yaml); `shoal design verify` measures
# the side-slip rate above the assumed bound in its runs' transients
# (docs/design.md), so the certificate holds only where that assumption does.
coefficients:
  m: 0.005
  Iz: 0.005
  X_udot: 0.02
  Y_vdot: 0.02
  N_rdot: 0.02
  X_uu: 0.02
  X_vv: 0.02
  Y_uv: 0.02
  Y_r: 0.02
  Y_vv: 0.02
  N_uv: 0.02
  N_vv: 0.02
  N_ur: 0.02
speed: [1.49, 1.51]      # m/s, nominal speed range u_d (a tenth of paper_auv.yaml's)
curvature: 0.012         # 1/m, a tenth of the paper's bound
leader_curvature: 0      # 1/m, formation is kept on straight lanes (turns are gathering)
measurement:             # the simulation's bounds (docs/control.md)
  s1: 0.0125
  y1: 0.0125
  psi: 0.00125
  du: 0.0025
  dr: 0.0005
  distance: 0.005
  bearing: 0.00075
gathering:               # initial offset from the slot, m
  along: 60
  across: 40
avoidance_geometry: [0.3, 0.8]   # -d(s)/d(u_f - u_l): cos of the line of sight to the leader (0.51 at the slot)
side_slip:               # ASSUMED, not proven by the certificate; `shoal design verify` measures them
  rate: 0.002             # |beta'|, rad/s
  acceleration: 0.002     # |beta''|, rad/s^2
  estimate_error: 0.002   # |beta'' - estimate| in the path-following feedforward, rad/s^2
