# A trapezoidal key in a matching V slot, no chamfer; contact states enumerated at load time.
#
# Frames as in peg.yaml: the world frame is the key's body frame at the mated pose, seated on the
# slot bottom (y = -1); the slot top is at y = 1.
#  V1 the key (counter-clockwise): a bottom 2 wide (K4-K1) and sides that widen upward at
#     10 degrees from the insertion axis over its length 2, up to a top 2 + 4 tan 10 deg =
#     2.70531 wide. No edge is parallel to v0 = [0, -1, 0]: a side lies on a wall that carries
#     force (wn . v0 = -sin 10 deg).
#  V2 the slot is the key's outline offset 0.05 horizontally at its sides, with walls of the same
#     10 degrees, as deep as the key (2), and no chamfer: the walls end at the top surface's
#     corners LC, RC (x = +-(1.05 + 2 tan 10 deg) = +-1.40265), the ends of the edge chain.
#  V3 at theta = 0 a side of the key is parallel to its wall: pushed 0.05 sideways it lies flush
#     on it, a line contact from K1 (or K4) on the wall up to the corner RC (or LC) on the side.
#  V4 lateral bound +-0.25: a contact point on a wall is the clearance plus the wall's outward
#     lean off its mated location (0.05 + 2 tan 10 deg = 0.40265 at the top). The bound keeps K1
#     at most 1.152 up the wall (0.879 below its top), so the flush segment of V3 is at least
#     0.879 long. With +-0.3 (+-0.35, +-0.4) it may be 0.59 (0.30, 0.015) long and the certified
#     mu_M falls to 0.527 (0.281, 0.0098), limited by det M > 0 of the face contact at its short
#     end with unequal frictions (docs/insertion.md, "Face contact"). The default initial set
#     lands inside the bound ([-0.073, 0.073], beyond the clearance).
#  V5 cut-off 0.2 short of seating (10% of the key's length).
schema_version: 1
name: vslot-key
description: Trapezoidal key (bottom 2, 10-degree sides, length 2) into a matching V slot with 0.05 clearance per side and no chamfer.

part:
  vertices:
    K1: [1.0, -1.0]
    K2: [1.3526539614, 1.0]
    K3: [-1.3526539614, 1.0]
    K4: [-1.0, -1.0]
  feature_points: [K1, K2, K3, K4]

fixture:
  vertices:
    LC: [-1.4026539614, 1.0]
    LB: [-1.05, -1.0]
    RB: [1.05, -1.0]
    RC: [1.4026539614, 1.0]
  edges:
    left_wall: [LC, LB]
    bottom: [LB, RB]
    right_wall: [RB, RC]

v0: [0.0, -1.0, 0.0]
theta_max_deg: 5.0

enumeration:
  lateral: [-0.25, 0.25]   # V4
  cut_off: 0.2             # V5
  round: 0.01

contact_states: auto
