# The Section VI peg with every drawing tolerance of issue 20, item 4, in one box: problems/peg-tolerances-chamfer.yaml's
# walls and chamfers, and problems/peg-grip.yaml's grip offset.
#
#  T1, T2 the walls (with their chamfers) translated by dx in [-0.02, 0.02] each, as in peg-tolerances.yaml.
#  T4, T5 each chamfer moved along its normal by [-0.025, 0.025] (its length 0.25 +- 0.05), as in
#     peg-tolerances-chamfer.yaml.
#  T6 grip: every part vertex translated by dy in [-0.01, 0.01] in the gripper (the body frame), as in peg-grip.yaml:
#     certified as a change of frame (docs/conditions.md section 8.1) at each corner of the four fixture ranges.
#  T3' lateral bound [-0.2, 0.2] as peg-tolerances-chamfer.yaml (a grip offset along y does not change the lateral
#     clearance).
#  Everything else as peg-auto.yaml (R1-R8 of peg.yaml).
schema_version: 1
name: peg-tolerances-all
description: The Section VI peg in a hole whose walls are each within +-0.02 and whose chamfers are each 0.25 +-
  0.05 long, the peg held within +-0.01 of its drawn place in the gripper.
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
  - {name: left_chamfer, edge: left_chamfer, offset: [-0.025, 0.025]}     # T4
  - {name: right_chamfer, edge: right_chamfer, offset: [-0.025, 0.025]}   # T5
  - {name: grip, vertices: [B1, B2, B3, B4], dy: [-0.01, 0.01]}     # T6
v0: [0.0, -1.0, 0.0]
theta_max_deg: 5.0
enumeration:
  lateral: [-0.2, 0.2]               # T3'
  cut_off: 0.3                       # R4
  round: 0.01
options: {margin: 1.0e-06, theta_sub_boxes: 1, delta_sub_boxes: 1, sliding_consistency: true, two_point_delta_box: geometric}
contact_states: auto
