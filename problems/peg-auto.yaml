# The Section VI peg of problems/peg.yaml, with its contact states enumerated at load time
# (`contact_states: auto`, docs/spec.md) instead of written by hand. The geometry is peg.yaml's;
# the enumeration settings are its readings R3 and R4:
#  R3 lateral: every contact point of the peg is at most the clearance (0.1) plus the chamfer
#     width (0.25/sqrt 2 = 0.17678) from its mated location, so a bottom vertex can land anywhere
#     on its chamfer face and no further (the top surface is not a fixture edge);
#  R4 cut_off: a state's contact vertex stays 0.3 short of seating.
# R5 and R6 are what the enumerator derives (`admsel enumerate problems/peg-auto.yaml` writes the
# list); tests/test_enumerate.py checks it against peg.yaml's hand-written states and mu_M.
schema_version: 1
name: peg-auto
description: The Section VI peg (problems/peg.yaml) with enumerated contact states.

part:
  vertices:
    B1: [1.0, -1.5]
    B2: [1.0, 1.5]
    B3: [-1.0, 1.5]
    B4: [-1.0, -1.5]
  feature_points: [B1, B2, B3, B4]

fixture:
  vertices:
    TL: [-1.2767766953, 1.5]
    LC: [-1.1, 1.3232233047]
    LB: [-1.1, -1.5]
    RB: [1.1, -1.5]
    RC: [1.1, 1.3232233047]
    TR: [1.2767766953, 1.5]
  edges:
    left_chamfer: [TL, LC]
    left_wall: [LC, LB]
    bottom: [LB, RB]
    right_wall: [RB, RC]
    right_chamfer: [RC, TR]

v0: [0.0, -1.0, 0.0]
theta_max_deg: 5.0

enumeration:
  lateral: [-0.2767767, 0.2767767]   # R3: clearance 0.1 + chamfer width 0.1767767
  cut_off: 0.3                       # R4
  round: 0.01                        # boxes rounded outward to 0.01 (degrees, lengths)

options:
  margin: 1.0e-6
  theta_sub_boxes: 1
  delta_sub_boxes: 1
  sliding_consistency: true
  two_point_delta_box: geometric

contact_states: auto
