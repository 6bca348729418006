# The peg of problems/peg-tolerances.yaml (both walls each within +-0.02 of the drawing) held in the gripper
# within +-0.01 of its drawn place along the insertion axis: one admittance certified for every geometry of
# that box (the walls at the corners of their box, the grip by the change of frame of docs/conditions.md
# section 8.1).
#
#  T1, T2 as peg-tolerances.yaml (each wall with its chamfer translated by dx in [-0.02, 0.02]).
#  T4 grip: every part vertex translated by dy in [-0.01, 0.01] in the gripper (the body frame): the law acts
#     about a gripper point up to 0.01 off the part's drawn origin. The mated locations stay where the fixture
#     puts them (the part, not the gripper, is mated).
#  T3 lateral bound as peg-tolerances.yaml (a grip offset along y does not change the lateral clearance).
#  Everything else as peg-tolerances.yaml.
schema_version: 1
name: peg-grip
description: The peg-tolerances peg and walls, the peg held within +-0.01 of its drawn place in the gripper.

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
  - {name: grip, vertices: [B1, B2, B3, B4], dy: [-0.01, 0.01]}     # T4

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
