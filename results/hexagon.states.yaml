# Contact states of problems/hexagon.yaml (sha256 687eeaf2141aab81), written by admsel enumerate 0.1.0.
# 6 states from 90 candidate contacts; boxes rounded outward to 0.01 degrees (theta) and 0.01 x length_scale = 0.012 (delta).
# Verification: 20000 reachable samples on an independent grid, 0 outside every box.
# Each note gives the unrounded box and the state's flags; docs/spec.md describes the enumeration.
schema_version: 1
name: hexagon
description: Tapered hexagonal peg (bottom 1.2, top 2.4, length 3) into a matching hole with 0.1 clearance and 45-degree
  chamfers.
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
  lateral: [-0.35, 0.35]
  cut_off: 0.3
  round: 0.01
contact_states:
- name: P2_on_right_wall
  type: v-e
  contacts:
  - part_vertex: P2
    fixture_edge: right_wall
    delta: [0.3, 2.330645762286]
  theta_deg: [0.0, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-0.00001, 5.00000] deg, delta [0.30096, 2.33065]'
- name: P5_on_left_wall
  type: v-e
  contacts:
  - part_vertex: P5
    fixture_edge: left_wall
    delta: [0.0, 2.04]
  theta_deg: [-theta_max, 0.0]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 0.00001] deg, delta [0.00000, 2.02969]'
- name: P1P2_on_RC
  type: e-v
  contacts:
  - part_edge: [P1, P2]
    fixture_vertex: RC
    delta: [0.528, 0.640312423743]
  theta_deg: [-theta_max, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 5.00000] deg, delta [0.53763, 0.64031]'
- name: P2P3_on_RC
  type: e-v
  contacts:
  - part_edge: [P2, P3]
    fixture_vertex: RC
    delta: [0.0, 2.04]
  theta_deg: [-theta_max, 0.0]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 0.00001] deg, delta [0.00000, 2.02969]'
- name: P4P5_on_LC
  type: e-v
  contacts:
  - part_edge: [P4, P5]
    fixture_vertex: LC
    delta: [0.468, 2.507987240797]
  theta_deg: [0.0, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-0.00001, 5.00000] deg, delta [0.47830, 2.50799]'
- name: P5P6_on_LC
  type: e-v
  contacts:
  - part_edge: [P5, P6]
    fixture_vertex: LC
    delta: [0.0, 0.108]
  theta_deg: [-theta_max, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 5.00000] deg, delta [0.00000, 0.10268]'
