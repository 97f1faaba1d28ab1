# Hand-picked gains by pole placement on the linearized error dynamics that
# the feedforward leaves (see docs/control.md). NOT certified: `shoal design`
# (issue 5) replaces this file with certified gains. Every number below is a
# design input; the paper fixes only h and the saturation levels.
certified: false
h: 0.2                 # control period, s (paper)
nominal_speed: 1.5     # u_d, m/s (design input; the paper gives none)
saturation:            # share of force / torque reserved for feedback (paper)
  force: 320           # N
  torque: 160          # N m
path_following:
  # m_u s1'' = k1 s1 + k2 s1': double pole at -0.3 1/s (m_u = 2434 kg)
  k1: -219
  k2: -1460
  # m_r psi''' = k3 u_d psi + k4 psi' + k5 psi'' (via y1' = u_d psi): triple pole at -0.25 1/s (m_r = 3610 kg m^2)
  k3: -37.6
  k4: -677
  k5: -2707
  k6: 150              # avoidance in formation: surge term on the distance error (N/m)
  pace_gain: 0.05      # avoidance in formation: its target's extra speed per metre of distance error (1/s)
  # nested saturations for large errors (outside the designed small-error region):
  s1_limit: 5          # m: at most -k1 s1_limit / k2 = 0.75 m/s asked above u_d
  y1_limit: 10         # m: approach angle at most about k3 y1_limit / k4 = 0.56 rad
  ds_limit: 2          # m: k6 ds at most 300 N, i.e. what k2 asks for 0.2 m/s of speed error
formation:
  # m_u ds'' = -0.514 (k1 ds + k2 ds'): double pole at -0.3 1/s
  k1: 426
  k2: 2841
  # m_r dtheta'' = -(k3 dtheta + k4 dtheta'): started from a double pole at -0.5 1/s
  # (k3 902, k4 3610), then picked from a sweep of closed-loop runs with the default
  # noise (k3 600..1400, k4 4000..9000, b_theta 0.5..0.8, 3 seeds, chain of 3; docs/control.md)
  k3: 1400
  k4: 6000
  mu: 4                # samples per period, at tau = h/4, h/2, 3h/4, h
  lambda_s: [0.1, 0.2, 0.3, 0.4]
  lambda_theta: [0.1, 0.2, 0.3, 0.4]
  # rate observers: least-squares slope over the period's samples, smoothed by b
  a_s: [-1.8, -0.6, 0.6, 1.8]
  a_theta: [-3.0, -1.0, 1.0, 3.0]
  b_s: 0.7
  b_theta: 0.5
gathering:
  speed_gain: 0.05     # extra speed per metre behind the slot, 1/s (avoidance in formation has pace_gain)
  max_extra_speed: 0.8 # m/s above the leader
  handover_ds: 1.5     # m
  handover_dtheta: 0.15  # rad
  lookahead: 12        # m, line-of-sight distance onto the approach line
  keep_clear: 10       # m, from other vehicles (its own leader too) and obstacles while gathering
  # gathering's own speed and course loops (before: path following's k2, k4, k5,
  # the hand-tuned values below)
  speed_feedback: -1460     # N per m/s
  course_feedback: -677     # N m per rad
  rate_feedback: -2707      # N m per rad/s
