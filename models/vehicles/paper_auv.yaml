# The paper's vehicle (Bychkov et al. 2018, Sec. II.A; model after Lapierre &
# Soetanto 2007). The paper fixes only m and Iz. Every hydrodynamic derivative
# below is a STAND-IN: the NPS AUV's non-dimensional coefficients (Fossen's
# Marine Systems Simulator, VESSELS/models/npsauv.m, after Healey & Lienard,
# IEEE J. Oceanic Eng. 18(3), 1993) made dimensional for a geometrically
# similar hull of the paper's mass: L = 5.3 m x (2200/5443)^(1/3) = 3.92 m,
# rho = 1025 kg/m^3, with r_k = rho/2 L^k (r2 = 7870, r3 = 30840, r4 = 120850,
# r5 = 473570 in SI units). Derivation: ../shared/reference/vehicle-and-control.md.
# Resulting m_u = 2434 kg, m_v = 3896 kg, m_r = 3610 kg m^2, m_ur = 1275 kg.
name: paper_auv
stand_in: true      # the coefficients are not the paper's (unpublished) vehicle's

m: 2200             # kg, from the paper
Iz: 2000            # kg m^2, from the paper

# Added mass (STAND-IN)
X_udot: -234        # kg,      r3 x NPS Xudot = -7.6e-3
Y_vdot: -1696       # kg,      r3 x NPS Yvdot = -5.5e-2
N_rdot: -1610       # kg m^2,  r5 x NPS Nrdot = -3.4e-3

# Surge, d_u = -X_uu u|u| - X_vv v^2 (STAND-IN)
X_uu: -30.3         # kg/m,    -r2 x NPS hull drag Cd0 = 3.85e-3
X_vv: 417           # kg/m,    r2 x NPS Xvv = +5.3e-2 (NPS sign: sway adds forward force)

# Sway, d_v = -Y_uv u v - Y_vv v|v|, and m_ur = m - Y_r (STAND-IN)
Y_uv: -787          # kg/m,    r2 x NPS Yv = -1.0e-1
Y_r: 925            # kg,      r3 x NPS Yr = +3.0e-2 (so m_ur = 1275 kg)
Y_vv: -394          # kg/m,    Y_v|v|: cross-flow drag, reference table (NPS strip drag, scaled)

# Yaw, d_r = -N_uv u v - N_vv v|v| - N_ur u r (STAND-IN)
N_uv: -228          # kg,      r3 x NPS Nv = -7.4e-3
N_vv: 0             # kg,      N_v|v|: zero, the NPS strip drag has no net yaw moment for a fore-aft symmetric strip
N_ur: -1934         # kg m,    r4 x NPS Nr = -1.6e-2

# Top surge speed (STAND-IN: the paper gives none). The controllers cancel
# d_u with their feedforward, so without a bound a feedback term held at +F_s
# accelerates the vehicle for ever. 3 m/s is below sqrt(F_s / -X_uu) = 3.25 m/s,
# where F_s alone would balance the drag, and is the speed up to which the
# integrator's 0.02 s sub-step is justified (docs/vehicle.md).
max_speed: 3.0      # m/s
