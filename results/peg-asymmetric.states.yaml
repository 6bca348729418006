# Contact states of problems/peg-asymmetric.yaml (sha256 6e308fc2871605b6), written by admsel enumerate 0.1.0.
# 8 states from 44 candidate contacts; boxes rounded outward to 0.01.
# Verification: 35033 reachable samples on an independent grid, 0 outside every box.
# Each note gives the unrounded box and the state's flags; docs/spec.md describes the enumeration.
schema_version: 1
name: peg-asymmetric
description: The Section VI peg in a hole with a 0.25 x 45 deg left and a 0.15 x 30 deg right chamfer, lateral bound
  [-0.25, 0.2].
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
  lateral: [-0.25, 0.2]
  cut_off: 0.3
  round: 0.01
contact_states:
- name: B1_on_right_wall
  type: v-e
  contacts:
  - part_vertex: B1
    fixture_edge: right_wall
    delta: [0.3, 2.925]
  theta_deg: [0.0, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [0.00000, 5.00000] deg, delta [0.30000, 2.92500]; B1_on_right_wall: pressed except
    where wn . v0 = 0 (an edge of the box)'
- name: B1_on_right_chamfer
  type: v-e
  contacts:
  - part_vertex: B1
    fixture_edge: right_chamfer
    delta: [0.0, 0.12]
  theta_deg: [-theta_max, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 5.00000] deg, delta [0.00000, 0.11547]'
- name: B4_on_left_chamfer
  type: v-e
  contacts:
  - part_vertex: B4
    fixture_edge: left_chamfer
    delta: [0.03, 0.25]
  theta_deg: [-theta_max, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 5.00000] deg, delta [0.03787, 0.25000]'
- name: B4_on_left_wall
  type: v-e
  contacts:
  - part_vertex: B4
    fixture_edge: left_wall
    delta: [0.0, 2.53]
  theta_deg: [-theta_max, 0.0]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 0.00000] deg, delta [0.00000, 2.52322]; B4_on_left_wall: pressed except
    where wn . v0 = 0 (an edge of the box)'
- name: B1B2_on_RC
  type: e-v
  contacts:
  - part_edge: [B1, B2]
    fixture_vertex: RC
    delta: [0.0, 2.63]
  theta_deg: [-theta_max, 0.0]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-5.00000, 0.00001] deg, delta [0.00000, 2.62500]; B1B2_on_RC: v0 is parallel to
    the contact, so it carries no force (wn . v0 = 0)'
- name: B3B4_on_LC
  type: e-v
  contacts:
  - part_edge: [B3, B4]
    fixture_vertex: LC
    delta: [0.47, 3.0]
  theta_deg: [0.0, theta_max]
  slide: [0.0, -1.0]
  note: 'enumerated box: theta [-0.00001, 5.00000] deg, delta [0.47678, 3.00000]; B3B4_on_LC: v0 is parallel to
    the contact, so it carries no force (wn . v0 = 0)'
- name: B3B4_on_LC+B1_on_right_wall
  type: e-v,v-e
  contacts:
  - part_edge: [B3, B4]
    fixture_vertex: LC
    delta: [0.31, 0.62]
  - part_vertex: B1
    fixture_edge: right_wall
    delta: [0.3, 0.63]
  theta_deg: [4.39, theta_max]
  slide: [0.0, -1.0]
  rotation: cw
  note: 'enumerated box: theta [4.39865, 5.00000] deg, delta [0.31548, 0.61794]; [0.30000, 0.62453]; B3B4_on_LC:
    v0 is parallel to the contact, so it carries no force (wn . v0 = 0)'
- name: B1B2_on_RC+B4_on_left_wall
  type: e-v,v-e
  contacts:
  - part_edge: [B1, B2]
    fixture_vertex: RC
    delta: [2.38, 2.79]
  - part_vertex: B4
    fixture_edge: left_wall
    delta: [2.09, 2.53]
  theta_deg: [-theta_max, -4.23]
  slide: [0.0, -1.0]
  rotation: ccw
  note: 'enumerated box: theta [-5.00000, -4.23796] deg, delta [2.38206, 2.78040]; [2.09691, 2.52322]; B1B2_on_RC:
    v0 is parallel to the contact, so it carries no force (wn . v0 = 0)'
