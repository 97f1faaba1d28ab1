# Specification H_r of the relay role: the rules by which the AUV that is
# both a follower and a leader (AUV1 of the chain AUV0 -> AUV1 -> AUV2)
# commands its own follower. Plant: G_f || G_link (follower_plant.yaml and
# relay_plant.yaml; the header of relay_plant.yaml describes both).
# docs/relay-supervisor.md has the argument, the checks and the phi table.
#
# The paper has no relay role. The rules are those the mission executive
# applied in C++ until now (Executive::drive_followers in sim/mission.cpp,
# docs/mission.md), now written as a specification:
#  R1 Never command a formation the relay does not keep itself. dMFL only
#     while the relay keeps the left formation (its own mode KLF), dMFR only
#     in KRF. A follower keeping formation on a relay on its own detour, or
#     braking to gather, closed to 1.6 m (docs/mission.md).
#  R2 While the relay keeps a formation, a follower that reads gathered for
#     that side gets the formation command, again if need be: a follower
#     whose own detour ended after the formation was made is back in G,
#     although MFL/MFR was its last command. A follower that reads
#     anything else (not yet gathered, on a detour, keeping or gathered for
#     the other side) is told to gather for the relay's side. A follower
#     that reads keeping the relay's formation gets nothing.
#  R3 While the relay does not keep a formation (G, OFA, OA, W), its
#     follower is told to gather for the side the relay itself gathers
#     for: the side of the last message it received (MFL and ML left, MFR
#     and MR right), as in the executive.
#  R4 No commands once the relay has surfaced (S), or once its follower is
#     out of the mission (fDone).
#  R5 Send only what the follower's supervisor accepts. This is not
#     written here: the link G_link takes nothing else. With it a
#     gathering command is never repeated: dML is refused in G1, which
#     only dML leads to. A formation command the follower would refuse is
#     preceded by the gathering command that makes it acceptable: dML
#     before dMFL from G2, dMR before dMFR from G1.
#
# How the state carries the rules:
#  * The relay's own mode. Which moves end or begin a formation depends on
#    the mode (MFL makes KLF from G but not from OFA; FSD leads from OFA to
#    G but from OA to W), so the specification follows G_f's seven modes
#    move by move. It refines them by the side last told (G, OFA, OA and W
#    each come as _L and _R; KLF is always left and KRF always right, and
#    S is part of END). Every move of G_f is a move here, in every state,
#    so H_r never disables an event of the relay's own supervisor: it only
#    watches them. The engine keeps one controllability status per event
#    name, so MFL, MFR, ML, MR and timeout are controllable here as in
#    G_f. That the relay supervisor never disables one is a test
#    (RelaySupervisor.NeverDisablesAnOwnEvent).
#  * The follower's reading, only while the relay keeps a formation: KLF
#    comes as KLF_hold, KLF_ready and KLF_other (and KRF likewise).
#    KLF_hold means nothing is to be commanded: there has been no reading
#    since the relay began keeping, or the follower keeps the left
#    formation too, or the formation command has just been sent. Outside a
#    formation the reading changes nothing, and it is not remembered.
#    Entering a formation, the relay therefore waits for a reading. The
#    executive reads the follower's latest status every period before it
#    decides (mission/relay_role.h does it in decide()), so that wait
#    lasts no time. Remembering the last reading in every mode would
#    multiply the ten side-refined modes (G, OFA, OA and W on each side,
#    KLF, KRF) by the five readings before fDone: 50 states and END,
#    against 15 here.
#  * What the follower was told: the state of G_link, not of H_r (R5).
#
# Chosen, not taken from the old C++:
#  * After dMFL (dMFR) the relay holds (KLF_hold) until the next reading.
#    The old C++ sent MFL again as soon as the outbox was acknowledged, for
#    as long as the last status said "gathered". It does so now as well,
#    because the next period's reading re-enables dMFL. But between
#    readings at most two commands follow one another, which a test checks.
#  * In KLF_ready both dMFL and dML are enabled. H_r cannot see G_link:
#    dML is the step a follower in G2 needs before dMFL, and the link
#    refuses dMFL there. In KF both are possible, and the decision layer
#    ranks the formation command first (mission/relay_role.h). In G1 only
#    dMFL is possible (dML is refused), and in G2 only dML.
#  * fDone ends the relay role for that follower (END), as does the
#    relay's own timeout (W -> S). Both are absorbing: S has no way out in
#    G_f, and a follower out of the mission keeps reporting done.
#
# All states are marked. K = Lm(G_f || G_link || H_r) is therefore marked
# where G_f is (G or S), as for the follower's own supervisor. Nonblocking
# then says that the relay role never keeps its vehicle from completing a
# task of its own. That the commands settle is the two-command test above.
name: H_r
states: [G_L, KLF_hold, KRF_hold, OFA_L, W_L, G_R, KLF_ready, KLF_other, KRF_ready, KRF_other, OFA_R, OA_L, OA_R, W_R, END]
initial: G_L
marked: [G_L, KLF_hold, KRF_hold, OFA_L, W_L, G_R, KLF_ready, KLF_other, KRF_ready, KRF_other, OFA_R, OA_L, OA_R, W_R, END]
events:
  # the relay's own events, as in G_f (follower_plant.yaml)
  MFR: controllable
  MFL: controllable
  OD: uncontrollable
  FSD: uncontrollable
  BR: uncontrollable
  LL: uncontrollable
  LF: uncontrollable
  ML: controllable
  MR: controllable
  timeout: controllable
  # commands to its follower and readings of it, as in G_link (relay_plant.yaml)
  dMFL: controllable
  dMFR: controllable
  dML: controllable
  dMR: controllable
  fKeepL: uncontrollable
  fKeepR: uncontrollable
  fReadyL: uncontrollable
  fReadyR: uncontrollable
  fBusy: uncontrollable
  fDone: uncontrollable
transitions:
  # ---- G_L: the relay gathers (G), last told the left side (the start) --
  # own moves, as G_f's G, with the side of each message
  - G_L MFL KLF_hold
  - G_L MFR KRF_hold
  - G_L ML G_L
  - G_L MR G_R
  - G_L OD OFA_L
  - G_L BR G_L
  - G_L LL W_L
  # R3: gather for the left side
  - G_L dML G_L
  # readings: nothing to remember outside a formation; R4 on fDone
  - G_L fKeepL G_L
  - G_L fKeepR G_L
  - G_L fReadyL G_L
  - G_L fReadyR G_L
  - G_L fBusy G_L
  - G_L fDone END
  # ---- G_R: the relay gathers, last told the right side -----------------
  - G_R MFL KLF_hold
  - G_R MFR KRF_hold
  - G_R ML G_L
  - G_R MR G_R
  - G_R OD OFA_R
  - G_R BR G_R
  - G_R LL W_R
  - G_R dMR G_R
  - G_R fKeepL G_R
  - G_R fKeepR G_R
  - G_R fReadyL G_R
  - G_R fReadyR G_R
  - G_R fBusy G_R
  - G_R fDone END
  # ---- OFA_L: the relay on its own detour (OFA), last told left ---------
  # own moves, as G_f's OFA: messages do not end the detour but set the side
  - OFA_L FSD G_L
  - OFA_L LL OA_L
  - OFA_L MFL OFA_L
  - OFA_L MFR OFA_R
  - OFA_L ML OFA_L
  - OFA_L MR OFA_R
  # R1: no formation while avoiding; R3: gather for the left side
  - OFA_L dML OFA_L
  - OFA_L fKeepL OFA_L
  - OFA_L fKeepR OFA_L
  - OFA_L fReadyL OFA_L
  - OFA_L fReadyR OFA_L
  - OFA_L fBusy OFA_L
  - OFA_L fDone END
  # ---- OFA_R ---------------------------------------------------------------
  - OFA_R FSD G_R
  - OFA_R LL OA_R
  - OFA_R MFL OFA_L
  - OFA_R MFR OFA_R
  - OFA_R ML OFA_L
  - OFA_R MR OFA_R
  - OFA_R dMR OFA_R
  - OFA_R fKeepL OFA_R
  - OFA_R fKeepR OFA_R
  - OFA_R fReadyL OFA_R
  - OFA_R fReadyR OFA_R
  - OFA_R fBusy OFA_R
  - OFA_R fDone END
  # ---- OA_L: the relay avoids alone (its own leader lost), last told left -
  # own moves, as G_f's OA
  - OA_L LF OFA_L
  - OA_L FSD W_L
  - OA_L MFL OA_L
  - OA_L MFR OA_R
  - OA_L ML OA_L
  - OA_L MR OA_R
  - OA_L dML OA_L
  - OA_L fKeepL OA_L
  - OA_L fKeepR OA_L
  - OA_L fReadyL OA_L
  - OA_L fReadyR OA_L
  - OA_L fBusy OA_L
  - OA_L fDone END
  # ---- OA_R ----------------------------------------------------------------
  - OA_R LF OFA_R
  - OA_R FSD W_R
  - OA_R MFL OA_L
  - OA_R MFR OA_R
  - OA_R ML OA_L
  - OA_R MR OA_R
  - OA_R dMR OA_R
  - OA_R fKeepL OA_R
  - OA_R fKeepR OA_R
  - OA_R fReadyL OA_R
  - OA_R fReadyR OA_R
  - OA_R fBusy OA_R
  - OA_R fDone END
  # ---- W_L: the relay waits for its own leader (W), last told left --------
  # own moves, as G_f's W; timeout surfaces it (S): R4
  - W_L LF G_L
  - W_L timeout END
  - W_L OD OA_L
  - W_L MFL W_L
  - W_L MFR W_R
  - W_L ML W_L
  - W_L MR W_R
  - W_L dML W_L
  - W_L fKeepL W_L
  - W_L fKeepR W_L
  - W_L fReadyL W_L
  - W_L fReadyR W_L
  - W_L fBusy W_L
  - W_L fDone END
  # ---- W_R -----------------------------------------------------------------
  - W_R LF G_R
  - W_R timeout END
  - W_R OD OA_R
  - W_R MFL W_L
  - W_R MFR W_R
  - W_R ML W_L
  - W_R MR W_R
  - W_R dMR W_R
  - W_R fKeepL W_R
  - W_R fKeepR W_R
  - W_R fReadyL W_R
  - W_R fReadyR W_R
  - W_R fBusy W_R
  - W_R fDone END
  # ---- KLF_hold: the relay keeps the left formation; nothing to command --
  # (no reading since it began keeping, or the follower keeps left too, or
  # dMFL was just sent). Own moves as G_f's KLF: MFL again keeps it and
  # its reading; MFR switches to the right formation, which needs a new
  # reading; ML, MR, OD, BR and LL end the formation.
  - KLF_hold MFL KLF_hold
  - KLF_hold MFR KRF_hold
  - KLF_hold ML G_L
  - KLF_hold MR G_R
  - KLF_hold OD OFA_L
  - KLF_hold BR G_L
  - KLF_hold LL W_L
  # readings (R2): keeps left: hold; gathered for left: ready; else: other
  - KLF_hold fKeepL KLF_hold
  - KLF_hold fReadyL KLF_ready
  - KLF_hold fKeepR KLF_other
  - KLF_hold fReadyR KLF_other
  - KLF_hold fBusy KLF_other
  - KLF_hold fDone END
  # ---- KLF_ready: keeping left, the follower reads gathered for left -----
  - KLF_ready MFL KLF_ready
  - KLF_ready MFR KRF_hold
  - KLF_ready ML G_L
  - KLF_ready MR G_R
  - KLF_ready OD OFA_L
  - KLF_ready BR G_L
  - KLF_ready LL W_L
  # R2: the formation command, then hold until the next reading; dML is
  # the step before it from G2 (the link refuses dMFL there)
  - KLF_ready dMFL KLF_hold
  - KLF_ready dML KLF_ready
  - KLF_ready fKeepL KLF_hold
  - KLF_ready fReadyL KLF_ready
  - KLF_ready fKeepR KLF_other
  - KLF_ready fReadyR KLF_other
  - KLF_ready fBusy KLF_other
  - KLF_ready fDone END
  # ---- KLF_other: keeping left, the follower reads anything else ---------
  - KLF_other MFL KLF_other
  - KLF_other MFR KRF_hold
  - KLF_other ML G_L
  - KLF_other MR G_R
  - KLF_other OD OFA_L
  - KLF_other BR G_L
  - KLF_other LL W_L
  # R2: gather for the left side (refused in G1: already told)
  - KLF_other dML KLF_other
  - KLF_other fKeepL KLF_hold
  - KLF_other fReadyL KLF_ready
  - KLF_other fKeepR KLF_other
  - KLF_other fReadyR KLF_other
  - KLF_other fBusy KLF_other
  - KLF_other fDone END
  # ---- KRF_hold / KRF_ready / KRF_other: the mirror images ---------------
  - KRF_hold MFR KRF_hold
  - KRF_hold MFL KLF_hold
  - KRF_hold ML G_L
  - KRF_hold MR G_R
  - KRF_hold OD OFA_R
  - KRF_hold BR G_R
  - KRF_hold LL W_R
  - KRF_hold fKeepR KRF_hold
  - KRF_hold fReadyR KRF_ready
  - KRF_hold fKeepL KRF_other
  - KRF_hold fReadyL KRF_other
  - KRF_hold fBusy KRF_other
  - KRF_hold fDone END
  - KRF_ready MFR KRF_ready
  - KRF_ready MFL KLF_hold
  - KRF_ready ML G_L
  - KRF_ready MR G_R
  - KRF_ready OD OFA_R
  - KRF_ready BR G_R
  - KRF_ready LL W_R
  - KRF_ready dMFR KRF_hold
  - KRF_ready dMR KRF_ready
  - KRF_ready fKeepR KRF_hold
  - KRF_ready fReadyR KRF_ready
  - KRF_ready fKeepL KRF_other
  - KRF_ready fReadyL KRF_other
  - KRF_ready fBusy KRF_other
  - KRF_ready fDone END
  - KRF_other MFR KRF_other
  - KRF_other MFL KLF_hold
  - KRF_other ML G_L
  - KRF_other MR G_R
  - KRF_other OD OFA_R
  - KRF_other BR G_R
  - KRF_other LL W_R
  - KRF_other dMR KRF_other
  - KRF_other fKeepR KRF_hold
  - KRF_other fReadyR KRF_ready
  - KRF_other fKeepL KRF_other
  - KRF_other fReadyL KRF_other
  - KRF_other fBusy KRF_other
  - KRF_other fDone END
  # ---- END: the relay surfaced, or its follower is out (R4) --------------
  # No commands. Every own move (G_f may be in any mode after fDone) and
  # every reading is accepted and changes nothing.
  - END MFR END
  - END MFL END
  - END OD END
  - END FSD END
  - END BR END
  - END LL END
  - END LF END
  - END ML END
  - END MR END
  - END timeout END
  - END fKeepL END
  - END fKeepR END
  - END fReadyL END
  - END fReadyR END
  - END fBusy END
  - END fDone END
