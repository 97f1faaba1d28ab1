# Fault injection: the paper's Sec. IV scenario (paper_sec4.yaml, identical
# otherwise) with the rock replaced by a wall across the whole area (and
# 60 m beyond it on both sides), 150 m from the start: no detour within the
# lane spacing exists (the leader would have to leave its lane by 85 m), so
# the "no feasible detour" fault path is exercised. Schema: docs/scenario.md.
#
# FROM THE PAPER: three identical AUVs (m = 2200 kg, Iz = 2000 kg m^2), the
# chain topology, s* = 11.66 m and theta* = -1.03 rad (left) / +1.03 rad
# (right), h = 0.2 s, F_s = 320 N, G_s = 160 N m (in the gains file), c_c = 0.12.
# CHOSEN HERE (the paper's Fig. 5 is lost and its text gives no numbers for
# them): the area, lanes, obstacle, start poses, sensors, link, current,
# duration, seed. Each choice is marked below.
name: blocked_lane
seed: 1                     # chosen
duration: 3000              # s, chosen: an upper bound (about 1900 s of lanes and turns at 1.5 m/s)
control_period: 0.2         # s, h (paper); must equal the gains file's h
integrator_substep: 0.02    # s, RK4 sub-step bound, h / 10 (docs/vehicle.md)

area:
  # Chosen: 400 m x 240 m, lanes along x.
  polygon: [[0, 0], [400, 0], [400, 240], [0, 240]]
  lane_heading_deg: 0
  # The first lane is flown along +x and the pattern advances to its LEFT
  # (+y), so the first lane is the lowest one (y = 20) and the left
  # formation's followers (10 m and 20 m to the left of the leader, at
  # y = 30 and 40) lie inside the area, over the strip being surveyed. With
  # first_turn: right the first lane would be the top one (y = 220) and the
  # left formation would put AUV2 on the border (y = 240), half its swath
  # outside the area.
  first_turn: left
  # Chosen: the formation's total swath. In a left or right formation the
  # three vehicles are 10 m apart abeam, so with a 20 m swath each they cover
  # 40 m.
  lane_spacing: 40

obstacles:
  # A wall 10 m thick from y = -60 to y = 300 (the area spans y 0..240).
  - {kind: polygon, vertices: [[150, -60], [160, -60], [160, 300], [150, 300]]}

current: {kind: none}       # chosen: still water (the paper has no current)

formation:                  # paper: s* = 11.66 m, |theta*| = 1.03 rad (6 m behind, 10 m abeam)
  slot_distance: 11.66
  slot_bearing: 1.03

fleet:
  # Chosen: the leader at the first lane's start (the area's corner strip),
  # the followers exactly in their left slots (6 m behind and 10 m to the
  # left of their own leader: AUV1 at (-6, 30), AUV2 at (-12, 40)), all at
  # the nominal speed 1.5 m/s, heading along the lane.
  - name: AUV0
    vehicle: models/vehicles/paper_auv.yaml
    start: [0, 20, 0, 1.5]    # x m, y m, heading deg, speed m/s
    role: leader
  - name: AUV1
    vehicle: models/vehicles/paper_auv.yaml
    start: [-6, 30, 0, 1.5]
    role: follower
    leader: AUV0
  - name: AUV2
    vehicle: models/vehicles/paper_auv.yaml
    start: [-12, 40, 0, 1.5]
    role: follower
    leader: AUV1

# Written by `shoal design synth` (docs/design.md): all four laws are
# certified, on the small box models/uncertainty/paper_auv_small.yaml,
# which is narrower than this mission (a hundredth of its measurement
# errors, curvature to 0.0006 1/m, gathering from 2 m by 2 m, keeping from
# a share of gathering's window set): in this mission it is a certified
# design, not a certified run.
gains: models/gains/mission.yaml

sensors:
  # Chosen: a forward-looking sonar of 60 m range and +-60 degrees, 0.5 m
  # range error; OD when an obstacle comes within 5 m of the path ahead.
  sonar: {range: 60, half_fov_deg: 60, range_noise: 0.5, detection_margin: 5}
  navigation_noise_scale: 1   # the measurement errors of docs/control.md, unscaled
  swath_width: 30             # m per vehicle (coverage), chosen: with the paper's rule the
                              # formation side flips after a detour, so the 40 m lanes must be
                              # covered whichever side the followers are on (20 m: 93.9 %)

link: {range: 500, delay: 0.5, loss_rate: 0}   # chosen: acoustic modem, no losses

supervisors:                # the paper's models (reconstructed, models/des/)
  leader_plant: models/des/leader_plant.yaml
  leader_spec: models/des/leader_spec.yaml
  follower_plant: models/des/follower_plant.yaml
  follower_spec: models/des/follower_spec.yaml
  relay_plant: models/des/relay_plant.yaml    # a follower that leads (AUV1): docs/relay-supervisor.md
  relay_spec: models/des/relay_spec.yaml

detour_clearance: 5         # m, chosen (as in the avoidance tests of docs/control.md)
wait_timeout: 120           # s, chosen: a vehicle that lost its partner waits this long, then surfaces
