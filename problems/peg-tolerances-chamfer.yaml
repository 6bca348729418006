# The Section VI peg with every drawing tolerance of its hole (issue 20, item 4): problems/peg-tolerances.yaml's
# walls, each within dx +-0.02 (the hole 2.2 +- 0.04 wide), and each chamfer's width within +-0.05 at its angle.
#
#  T1, T2 the walls (with their chamfers) translated, as in peg-tolerances.yaml.
#  T4, T5 each chamfer moved along its normal by [-0.025, 0.025] (`edge:` entries, docs/spec.md): at 45 deg its ends
#     slide along the wall and the top surface by sqrt(2) times that, so the chamfer's length is 0.25 +- 0.05 (its
#     width across the hole 0.1768 +- 0.0354). Positive is into the free space: a shorter chamfer.
#  T3' lateral bound [-0.2, 0.2]: below the narrowest geometry's clearance plus its narrowest chamfer width
#     (0.08 + 0.1414 = 0.2214), so that no geometry lets the peg land flat on a chamfer's top corner.
#  Everything else as peg-auto.yaml (R1-R8 of peg.yaml).
schema_version: 1
name: peg-tolerances-chamfer
description: The Section VI peg in a hole whose walls are each within +-0.02 and whose chamfers are each 0.25 +-
  0.05 long.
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
- name: right_wall
  vertices: [RB, RC, TR]
  dx: [-0.02, 0.02]
- name: left_wall
  vertices: [TL, LC, LB]
  dx: [-0.02, 0.02]
- name: left_chamfer
  edge: left_chamfer
  offset: [-0.025, 0.025]
- name: right_chamfer
  edge: right_chamfer
  offset: [-0.025, 0.025]
v0: [0.0, -1.0, 0.0]
theta_max_deg: 5.0
enumeration:
  lateral: [-0.2, 0.2]
  cut_off: 0.3
  round: 0.01
options: {margin: 1.0e-06, theta_sub_boxes: 1, delta_sub_boxes: 1, sliding_consistency: true, two_point_delta_box: geometric}
contact_states: auto
