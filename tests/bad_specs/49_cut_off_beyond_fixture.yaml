# The peg-in-hole example of Huang & Schimmels (2004), Section VI, Fig. 7.
# Every reading the paper leaves open is written down here; docs/spec.md explains the format
# and docs/reproduction.md what each reading does to the optimum.
#
# Frames: the world frame is the peg's body frame when properly mated (peg centred, seated
# flush on the hole bottom), so each feature point's mated location has the same coordinates
# as the vertex itself. Units: lengths as in the paper, angles in degrees.
#
# Readings (the paper does not say):
#  R1 hole depth = peg length 3: the hole top (and the fixture's top surface) is at y = 1.5,
#     the hole bottom at y = -1.5.
#  R2 "chamfer length 0.25" is the length of the slanted 45-degree face, so each chamfer is
#     0.25/sqrt(2) = 0.17678 wide and deep; the wall-top corners are at y = 1.32322.
#  R3 translational misalignment up to the chamfer width: the bottom vertex lands anywhere on
#     the chamfer face (delta over the whole face).
#  R4 insertion cut-off: states stop when the contact vertex is 0.3 above the hole bottom
#     (10% of the peg length). At the seated pose every wall state has margin exactly 0
#     for any A (error vectors horizontal, motion vertical), so the range must stop short.
#  R5 reachable states: six one-point states (each bottom vertex on its chamfer and on its
#     wall, {v-e}; each side edge on the wall-top corner of its side, {e-v}) and two two-point
#     states {e-v, v-e} (a bottom vertex on a wall, the opposite side edge on the opposite
#     wall-top corner), which exist only for |theta| >= 4.3987 deg with the cut-off R4.
#  R6 a wall contact presses only when the peg tilts toward that wall (wn . v0 < 0): the
#     right wall for theta >= 0, the left wall for theta <= 0; likewise a side edge touches
#     its wall-top corner only when tilted toward it (the bottom vertex would otherwise hit
#     the wall first).
#  R7 two-point delta box: 'geometric' is the range the state really covers (computed from
#     the geometry above); 'paper' is the width-1 box of Section VI, placed at the top of the
#     side edge so that it contains the geometric range. Select with options.two_point_delta_box.
#  R8 friction: mu1 and mu2 vary independently in [0, mu_M] (a superset of mu1 = mu2).
schema_version: 1
name: peg
description: Huang & Schimmels (2004) Section VI rectangular peg, 3 x 2, into a 2.2 hole with 45-degree chamfers.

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

# Used only by --guarantee insertion, which enumerates the states up to its certified tilt (the
# hand-written states below are the instant guarantee's): R3 and R4, as in problems/peg-auto.yaml.
# The initial set (initial:, not given) is the default: |theta0| <= 5 deg, the lateral offsets
# that land inside the chamfers ([-0.125, 0.125]), 0.02 above the fixture.
enumeration:
  lateral: [-0.2767767, 0.2767767]
  cut_off: 1000000.0
  round: 0.01

options:
  margin: 1.0e-6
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
      # bottom-right vertex on the right wall; delta from RB (0.2947 at theta = 4.39 deg).
      - {part_vertex: B1, fixture_edge: right_wall, delta: [0.29, 0.63]}
    theta_deg: [4.39, theta_max]   # R5: exists only for theta in [4.3987, 5] deg
    slide: [0.0, -1.0]
    rotation: cw                   # error-reducing: the tilt decreases

  - name: two_point_cw_tilt
    type: e-v,v-e
    contacts:
      - part_edge: [B1, B2]
        fixture_vertex: RC
        delta: {geometric: [2.38, 2.69], paper: [2.0, 3.0]}
      - {part_vertex: B4, fixture_edge: left_wall, delta: [2.19, 2.53]}    # 2.5285 at -4.39 deg
    theta_deg: [-theta_max, -4.39]
    slide: [0.0, -1.0]
    rotation: ccw
