# The Section VI peg (problems/peg.yaml) in a hole whose chamfers differ, with a lateral bound
# that is not symmetric; contact states enumerated at load time (`contact_states: auto`).
#
# Frames and the peg as in peg.yaml (world frame = mated body frame, hole bottom at y = -1.5,
# hole top at y = 1.5, clearance 0.1 each side).
#  A1 left chamfer: face length 0.25 at 45 degrees (as peg.yaml R2): 0.17678 wide and deep, so
#     TL = (-1.27678, 1.5), LC = (-1.1, 1.32322).
#  A2 right chamfer: face length 0.15 at 30 degrees to the horizontal (the top surface): 0.12990
#     wide and 0.075 deep, so RC = (1.1, 1.425), TR = (1.22990, 1.5). The right wall is longer.
#  A3 lateral bound [-0.25, 0.2]: a contact point of the peg is at most 0.25 left and 0.2 right of
#     its mated location. On the left a bottom vertex lands on the outer 0.226 of the chamfer
#     face only (x >= -1.25); on the right on the inner 0.115 of it (x <= 1.2); neither reaches the
#     top surface.
#  A4 cut-off 0.3 short of seating (peg.yaml R4).
schema_version: 1
name: peg-asymmetric
description: The Section VI peg in a hole with a 0.25 x 45 deg left and a 0.15 x 30 deg right chamfer, lateral bound [-0.25, 0.2].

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
    RC: [1.1, 1.425]
    TR: [1.2299038106, 1.5]
  edges:
    left_chamfer: [TL, LC]
    left_wall: [LC, LB]
    bottom: [LB, RB]
    right_wall: [RB, RC]
    right_chamfer: [RC, TR]

v0: [0.0, -1.0, 0.0]
theta_max_deg: 5.0

enumeration:
  lateral: [-0.25, 0.2]   # A3
  cut_off: 0.3            # A4
  round: 0.01

contact_states: auto
