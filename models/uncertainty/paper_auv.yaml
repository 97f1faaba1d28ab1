# The uncertainty box of issue 5's example: +-5 % on mass and inertia, +-20 %
# on every hydrodynamic derivative, the measurement errors of docs/control.md,
# the paper's curvature bound. Every number is a design input; the paper gives
# none. With the paper's laws, `shoal design synth` does NOT certify any law
# on this box yet (docs/design.md says why); paper_auv_reduced.yaml is the box
# the path-following law is certified on.
coefficients:
  m: 0.05
  Iz: 0.05
  X_udot: 0.2
  Y_vdot: 0.2
  N_rdot: 0.2
  X_uu: 0.2
  X_vv: 0.2
  Y_uv: 0.2
  Y_r: 0.2
  Y_vv: 0.2
  N_uv: 0.2
  N_vv: 0.2
  N_ur: 0.2
speed: [1.4, 1.6]        # m/s, nominal speed range u_d: the missions run at 1.5
curvature: 0.12          # 1/m, the paper's bound on planned paths
leader_curvature: 0      # 1/m, formation is kept on straight lanes (turns are gathering)
measurement:             # the simulation's bounds (docs/control.md)
  s1: 0.05
  y1: 0.05
  psi: 0.005
  du: 0.01
  dr: 0.002
  distance: 0.02
  bearing: 0.003
gathering:               # initial offset from the slot, m
  along: 60
  across: 40
avoidance_geometry: [0.3, 0.8]   # -d(s)/d(u_f - u_l): cos of the line of sight to the leader (0.51 at the slot)
