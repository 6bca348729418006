# The Section VI peg of problems/peg-auto.yaml in a hole whose two walls are each placed within
# +-0.02 of the drawing (the hole 2.2 +- 0.04 wide, its axis up to 0.02 off): one admittance
# certified for every geometry of that box (`tolerances:`, docs/spec.md; the certificate,
# docs/conditions.md section 8).
#
#  T1 right wall: RB, RC and TR (the wall with its chamfer) translated together by dx in [-0.02, 0.02].
#  T2 left wall: TL, LC and LB the same, independently of T1. Each moves whole edges without turning
#     them (the bottom edge only stretches), which the certificate needs.
#  T3 lateral bound [-0.25, 0.25]: below the narrowest geometry's clearance plus chamfer width
#     (0.08 + 0.1768 = 0.2568), so that no geometry lets the peg land flat on a chamfer's top corner.
#  Everything else as peg-auto.yaml (R1-R8 of peg.yaml).
schema_version: 1
name: peg-tolerances
description: The Section VI peg in a hole whose walls are each within +-0.02 of the drawing.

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

tolerances:
  - {name: right_wall, vertices: [RB, RC, TR], dx: [-0.02, 0.02]}   # T1
  - {name: left_wall, vertices: [TL, LC, LB], dx: [-0.02, 0.02]}    # T2

v0: [0.0, -1.0, 0.0]
theta_max_deg: 5.0

enumeration:
  lateral: [-0.25, 0.25]             # T3
  cut_off: 0.3                       # R4
  round: 0.01

options:
  margin: 1.0e-6
  theta_sub_boxes: 1
  delta_sub_boxes: 1
  sliding_consistency: true
  two_point_delta_box: geometric

contact_states: auto
