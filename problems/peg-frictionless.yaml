# The frictionless special case (Huang & Schimmels 2003) of the peg-in-hole example:
# the geometry, states and readings R1-R8 of problems/peg.yaml, with mu_M fixed to 0 and the
# objective the certificate margin (options.objective: margin): among all admittances (trace 1),
# the one whose certificate rows are all farthest from 0, every row C z(A, 0) <= -margin_M.
# The readings of the paper's Section VI are documented in problems/peg.yaml.
schema_version: 1
name: peg-frictionless
description: The Section VI peg of Huang & Schimmels (2004) without friction (mu_M = 0), maximising the certificate margin.

part:
  # Body frame at the peg centre, axes along its edges; counter-clockwise.
  vertices:
    B1: [1.0, -1.5]    # bottom right
    B2: [1.0, 1.5]     # top right
    B3: [-1.0, 1.5]    # top left
    B4: [-1.0, -1.5]   # bottom left
  feature_points: [B1, B2, B3, B4]

fixture:
  # World frame = mated body frame. Each edge is walked with the free space (the peg) on its left.
  vertices:
    TL: [-1.2767766953, 1.5]       # top surface meets left chamfer
    LC: [-1.1, 1.3232233047]       # left chamfer meets left wall (wall-top corner)
    LB: [-1.1, -1.5]               # left wall meets hole bottom
    RB: [1.1, -1.5]
    RC: [1.1, 1.3232233047]
    TR: [1.2767766953, 1.5]
  edges:
    left_chamfer: [TL, LC]
    left_wall: [LC, LB]
    bottom: [LB, RB]
    right_wall: [RB, RC]
    right_chamfer: [RC, TR]

v0: [0.0, -1.0, 0.0]     # nominal twist, body frame (Section VI)
theta_max_deg: 5.0

options:
  objective: margin       # mu_M = 0; maximise the smallest row margin
  margin: 1.0e-6          # the least margin accepted (below it: infeasible)
  theta_sub_boxes: 1
  delta_sub_boxes: 1
  sliding_consistency: true
  two_point_delta_box: geometric

contact_states:
  - name: left_chamfer
    type: v-e
    contacts:
      - {part_vertex: B4, fixture_edge: left_chamfer, delta: [0.0, 0.25]}
    theta_deg: [-theta_max, theta_max]
    slide: [0.0, -1.0]         # the peg slides down the chamfer

  - name: right_chamfer
    type: v-e
    contacts:
      - {part_vertex: B1, fixture_edge: right_chamfer, delta: [0.0, 0.25]}
    theta_deg: [-theta_max, theta_max]
    slide: [0.0, -1.0]

  - name: left_wall
    type: v-e
    contacts:
      # delta from LC down the wall; stops 0.3 above the bottom (R4).
      - {part_vertex: B4, fixture_edge: left_wall, delta: [0.0, 2.5232233047]}
    theta_deg: [-theta_max, 0.0]   # R6
    slide: [0.0, -1.0]

  - name: right_wall
    type: v-e
    contacts:
      # delta from RB up the wall.
      - {part_vertex: B1, fixture_edge: right_wall, delta: [0.3, 2.8232233047]}
    theta_deg: [0.0, theta_max]    # R6
    slide: [0.0, -1.0]

  - name: left_side
    type: e-v
    contacts:
      # delta from B3 down the left edge: from the cut-off (B4 0.3 above the bottom; at
      # theta = 5 deg that is delta = 3 - 2.52322/cos 5deg = 0.46715) to B4.
      - {part_edge: [B3, B4], fixture_vertex: LC, delta: [0.467, 3.0]}
    theta_deg: [0.0, theta_max]    # R6
    slide: [0.0, -1.0]
    note: v0 is parallel to the edge, so the contact carries no force (wn . v0 = 0).

  - name: right_side
    type: e-v
    contacts:
      - {part_edge: [B1, B2], fixture_vertex: RC, delta: [0.0, 2.533]}
    theta_deg: [-theta_max, 0.0]
    slide: [0.0, -1.0]
    note: v0 is parallel to the edge, so the contact carries no force (wn . v0 = 0).

  - name: two_point_ccw_tilt
    type: e-v,v-e
    contacts:
      # left edge on the left wall-top corner; delta from B3 (R7).
      - part_edge: [B3, B4]
        fixture_vertex: LC
        delta: {geometric: [0.31, 0.62], paper: [0.0, 1.0]}
      # bottom-right vertex on the right wall; delta from RB.
      - {part_vertex: B1, fixture_edge: right_wall, delta: [0.3, 0.63]}
    theta_deg: [4.39, theta_max]   # R5: exists only for theta in [4.3987, 5] deg
    slide: [0.0, -1.0]
    rotation: cw                   # error-reducing: the tilt decreases

  - name: two_point_cw_tilt
    type: e-v,v-e
    contacts:
      - part_edge: [B1, B2]
        fixture_vertex: RC
        delta: {geometric: [2.38, 2.69], paper: [2.0, 3.0]}
      - {part_vertex: B4, fixture_edge: left_wall, delta: [2.19, 2.5232233047]}
    theta_deg: [-theta_max, -4.39]
    slide: [0.0, -1.0]
    rotation: ccw
