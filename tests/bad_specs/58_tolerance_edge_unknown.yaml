# tolerance empty
schema_version: 1
name: peg-tolerances
description: The Section VI peg in a hole whose walls are each within +-0.02 of the
  drawing.
part:
  vertices:
    B1:
    - 1.0
    - -1.5
    B2:
    - 1.0
    - 1.5
    B3:
    - -1.0
    - 1.5
    B4:
    - -1.0
    - -1.5
  feature_points:
  - B1
  - B2
  - B3
  - B4
fixture:
  vertices:
    TL:
    - -1.2767766953
    - 1.5
    LC:
    - -1.1
    - 1.3232233047
    LB:
    - -1.1
    - -1.5
    RB:
    - 1.1
    - -1.5
    RC:
    - 1.1
    - 1.3232233047
    TR:
    - 1.2767766953
    - 1.5
  edges:
    left_chamfer:
    - TL
    - LC
    left_wall:
    - LC
    - LB
    bottom:
    - LB
    - RB
    right_wall:
    - RB
    - RC
    right_chamfer:
    - RC
    - TR
tolerances:
- {name: c, edge: left_rim, offset: [-0.02, 0.02]}
v0:
- 0.0
- -1.0
- 0.0
theta_max_deg: 5.0
enumeration:
  lateral:
  - -0.25
  - 0.25
  cut_off: 0.3
  round: 0.01
options:
  margin: 1.0e-06
  theta_sub_boxes: 1
  delta_sub_boxes: 1
  sliding_consistency: true
  two_point_delta_box: geometric
contact_states: auto
