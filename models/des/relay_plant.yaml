# The relay role's link to its own follower, G_link: one of the two plant
# components of the relay supervisor (docs/relay-supervisor.md). The relay is
# the AUV that is both a follower and a leader (AUV1 of the chain AUV0 ->
# AUV1 -> AUV2). Its relay supervisor is synthesized from
#
#   plant  G_r = G_f || G_link
#          G_f    = follower_plant.yaml, the vehicle's own generator,
#                   unchanged: the same states, events and transitions
#                   that its follower supervisor runs on. Every one of
#                   its events is shared by name with the follower models.
#          G_link = this file
#   spec   H_r = relay_spec.yaml
#
# shoal des check --plant follower_plant.yaml --plant relay_plant.yaml \
#                 --spec relay_spec.yaml
#
# Nothing here is taken from the paper. The paper has no relay role:
# combining the two roles is its "immediate research line". What is taken
# from other models of this project:
#  * the commands are the paper's four messages MFL, MFR, ML and MR, sent
#    downstream. They are named dMFL, dMFR, dML and dMR so that they differ
#    from the MFL, MFR, ML and MR the relay itself receives (events of G_f);
#  * the states are those of the follower's specification H_f
#    (follower_spec.yaml) projected on the messages, as in its header and
#    in docs/follower-supervisor.md. G1 is where the leader gathers for the
#    left formation (the start, or after ML), G2 where it gathers for the
#    right one (after MR), KF where it keeps a formation (after MFL or MFR).
#    The commands sent so far fix the state.
#
# Chosen here, each with its reason:
#  * The link takes only commands that the follower's supervisor accepts on
#    arrival. Where H_f would refuse a command, the command is not a move of
#    the link: a refused message would be logged as REFUSED, a violation,
#    and would not change the follower. The relay's specification can
#    therefore not enable a refused command. Phi shows such a command as
#    "-" (not possible), and a command the relay's rules forbid as "0". The
#    copy of H_f is checked against follower_spec.yaml, with the follower's
#    LL and LF interleaved freely, in tests/des/test_relay_spec.cpp and in
#    docs/relay-supervisor.md.
#  * H_f's LL, LF, timeout and LOST are left out. After its follower's LL
#    H_f is in LOST, which accepts every message, and after LF it is in KF,
#    which also accepts every message. Either way a command accepted here is
#    accepted there, and the first command after LF puts H_f back into the
#    state this file has. So G_link is a conservative shadow of H_f: it
#    refuses at most what H_f refuses, and is exact when no LL intervenes.
#    The old C++ shadow (mission/message_shadow.h) forgot its last command
#    at LL, and then sent a gathering command again. The link is
#    acknowledged and resent now, so nothing is lost unseen, and the
#    resend is not needed.
#  * The follower's status reports arrive as readings, uncontrollable and
#    possible in every state. The status decides nothing about the link:
#    every reading is a self-loop here. The relay's specification reads
#    them.
name: G_link
states: [G1, G2, KF]
initial: G1
marked: [G1, G2, KF]
events:
  # Commands to the relay's own follower: the relay's choices.
  dMFL: controllable     # "make the left formation": keep the left formation on the relay
  dMFR: controllable     # "make the right formation"
  dML: controllable      # "gather for the left formation"
  dMR: controllable      # "gather for the right formation"
  # Readings of the follower's latest status report (sim/mission.cpp's
  # status payload). It sends exactly one of them and resends it until
  # acknowledged:
  fKeepL: uncontrollable   # it keeps the left formation (KLF)
  fKeepR: uncontrollable   # it keeps the right formation (KRF)
  fReadyL: uncontrollable  # it is in G for the left side, inside the keeping law's handover set
  fReadyR: uncontrollable  # it is in G for the right side, likewise
  fBusy: uncontrollable    # none of these: gathering, on its own detour, waiting, or not heard from yet
  fDone: uncontrollable    # it is out of the mission (surfaced); it stays out
transitions:
  # G1: the start, or after dML. Only the left formation can be made
  # (dMFL). dMR changes the side. dML again would be refused: G1 is where
  # ML leads.
  - G1 dMFL KF
  - G1 dMR G2
  # G2: after dMR, the mirror image of G1.
  - G2 dMFR KF
  - G2 dML G1
  # KF: after dMFL or dMFR. Every command is accepted: the same formation
  # again (a follower back in G after its own detour needs it), the other
  # formation (the U-turn), or gathering for either side.
  - KF dMFL KF
  - KF dMFR KF
  - KF dML G1
  - KF dMR G2
  # Readings arrive in every state and leave the link as it is.
  - G1 fKeepL G1
  - G1 fKeepR G1
  - G1 fReadyL G1
  - G1 fReadyR G1
  - G1 fBusy G1
  - G1 fDone G1
  - G2 fKeepL G2
  - G2 fKeepR G2
  - G2 fReadyL G2
  - G2 fReadyR G2
  - G2 fBusy G2
  - G2 fDone G2
  - KF fKeepL KF
  - KF fKeepR KF
  - KF fReadyL KF
  - KF fReadyR KF
  - KF fBusy KF
  - KF fDone KF
