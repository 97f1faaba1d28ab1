# A small box, the one all four laws of models/gains/mission.yaml (the
# gains `shoal run` uses) are certified on: a two-hundredth of
# paper_auv.yaml's half-widths (+-0.025 % on mass and inertia, +-0.1 % on
# the hydrodynamic derivatives, speed 1.4995-1.5005 m/s, curvature up to
# 0.0006 1/m) and a hundredth of the simulation's measurement-error bounds.
# Gathering's initial offset is 2 m along and 2 m across its slot (outside
# the 1.5 m handover set), what mission.yaml's gathering gains (the
# hand-tuned ones, keep_clear 8 m) certify from. Gentler gains certify from
# further (12 m by 4 m with speed gain 0.01 1/s, lookahead 24 m) but
# re-form too slowly or too close to the others for the mission
# (docs/design.md).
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
  along: 2
  across: 2
avoidance_geometry: [0.3, 0.8]   # -d(s)/d(u_f - u_l): cos of the line of sight to the leader (0.51 at the slot)
# The shape of formation keeping's start set: gathering's window set (a
# 0.164 m, c 0.111 m, dV 0.0091 m/s, dpsi 0.0103 rad, r 0.0037 rad/s, v
# 0.0043 m/s with mission.yaml's gathering gains) as the keeper reads it:
# |ds| <= hypot(a, c), |dtheta| <= asin(hypot(a, c) / s*) + dpsi, the speed
# and course against the lane with the leader's errors added (rounded up).
# The certificate enters from the largest share of it that closes
# (docs/design.md): below 1, the chain gathering -> keeping is not closed.
formation_start:
  ds: 0.2
  dtheta: 0.028
  dV: 0.0095
  dpsi: 0.011
  r: 0.0038
  v: 0.0043
