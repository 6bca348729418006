# A tapered hexagonal peg into a matching chamfered hole; contact states enumerated at load time.
#
# Frames as in peg.yaml: the world frame is the peg's body frame at the mated pose, seated on
# the hole bottom (y = -1.5); the hole top is at y = 1.5.
#  H1 the peg (counter-clockwise): a flat bottom 1.2 wide (P6-P1), bevels up to the shoulders
#     P2, P5 at y = -1.0, and sides tapering outward by 0.2 over 2.5 (4.57 degrees from the
#     insertion axis) up to a top 2.4 wide. No edge is parallel to v0 = [0, -1, 0]: the side
#     edges make 4.57 degrees with it, so a side edge on a wall-top corner ({e-v}) carries force
#     (wn . v0 = -0.080), unlike the rectangular peg's.
#  H2 the hole is the peg's outline offset 0.1 horizontally (bottom, bevels, tapered walls), with
#     45-degree chamfers of face length 0.25 at the top (0.17678 wide and deep), so the wall-top
#     corners are at y = 1.32322, x = +-(1.1 + 0.2 * 2.32322 / 2.5) = +-1.28586.
#  H3 lateral bound +-0.35: wide enough for a shoulder vertex to land on a chamfer (it needs
#     more than 0.28), narrow enough that no vertex reaches the top surface.
#  H4 cut-off 0.3 short of seating (peg.yaml R4); the bevels are below it.
schema_version: 1
name: hexagon
description: Tapered hexagonal peg (bottom 1.2, top 2.4, length 3) into a matching hole with 0.1 clearance and 45-degree chamfers.

part:
  vertices:
    P1: [0.6, -1.5]
    P2: [1.0, -1.0]
    P3: [1.2, 1.5]
    P4: [-1.2, 1.5]
    P5: [-1.0, -1.0]
    P6: [-0.6, -1.5]
  feature_points: [P1, P2, P3, P4, P5, P6]

fixture:
  vertices:
    TL: [-1.4626345597, 1.5]
    LC: [-1.2858578644, 1.3232233047]
    LS: [-1.1, -1.0]
    LB: [-0.7, -1.5]
    RB: [0.7, -1.5]
    RS: [1.1, -1.0]
    RC: [1.2858578644, 1.3232233047]
    TR: [1.4626345597, 1.5]
  edges:
    left_chamfer: [TL, LC]
    left_wall: [LC, LS]
    left_bevel: [LS, LB]
    bottom: [LB, RB]
    right_bevel: [RB, RS]
    right_wall: [RS, RC]
    right_chamfer: [RC, TR]

v0: [0.0, -1.0, 0.0]
theta_max_deg: 5.0

enumeration:
  lateral: [-0.35, 0.35]   # H3
  cut_off: 0.3             # H4
  round: 0.01

contact_states: auto
