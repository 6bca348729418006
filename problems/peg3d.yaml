# The paper's peg (Huang & Schimmels 2004, Section VI) extruded: a 2 x 2 x 3 square peg into a
# 2.2 x 2.2 hole with 45-degree chamfers whose slanted face is 0.25 long (R2 of problems/peg.yaml: each
# chamfer 0.25/sqrt(2) = 0.1767767 wide and deep), the hole 3 deep (R1). Its x-z and y-z sections are
# problems/peg.yaml. docs/spatial.md explains the format.
#
# Frames: the world frame is the peg's body frame when mated (centred, seated on the hole bottom
# z = -1.5); the hole's top surface is z = 1.5. The fixture is four mitred wall pieces (each a trapezoid
# in plan, |y| <= x for the +x wall, with its chamfer bevelled off the inner top edge: convex) and a
# bottom plate.
schema_version: 1
dimension: 3
name: peg3d
description: The paper's 3 x 2 peg extruded to a 2 x 2 x 3 square peg, into a 2.2 x 2.2 hole with 45-degree chamfers.

part:
  vertices:
    B1: [1, -1, -1.5]
    B2: [1, 1, -1.5]
    B3: [-1, 1, -1.5]
    B4: [-1, -1, -1.5]
    T1: [1, -1, 1.5]
    T2: [1, 1, 1.5]
    T3: [-1, 1, 1.5]
    T4: [-1, -1, 1.5]
  feature_points: [B1, B2, B3, B4, T1, T2, T3, T4]

fixture:
  pieces:
    wall_px: [[1.1, -1.1, -1.5], [1.1, -1.1, 1.323223305], [1.276776695, -1.276776695, 1.5], [2.5, -2.5, 1.5], [2.5, -2.5, -1.5], [1.1, 1.1, -1.5], [1.1, 1.1, 1.323223305], [1.276776695, 1.276776695, 1.5], [2.5, 2.5, 1.5], [2.5, 2.5, -1.5]]
    wall_py: [[1.1, 1.1, -1.5], [1.1, 1.1, 1.323223305], [1.276776695, 1.276776695, 1.5], [2.5, 2.5, 1.5], [2.5, 2.5, -1.5], [-1.1, 1.1, -1.5], [-1.1, 1.1, 1.323223305], [-1.276776695, 1.276776695, 1.5], [-2.5, 2.5, 1.5], [-2.5, 2.5, -1.5]]
    wall_mx: [[-1.1, 1.1, -1.5], [-1.1, 1.1, 1.323223305], [-1.276776695, 1.276776695, 1.5], [-2.5, 2.5, 1.5], [-2.5, 2.5, -1.5], [-1.1, -1.1, -1.5], [-1.1, -1.1, 1.323223305], [-1.276776695, -1.276776695, 1.5], [-2.5, -2.5, 1.5], [-2.5, -2.5, -1.5]]
    wall_my: [[-1.1, -1.1, -1.5], [-1.1, -1.1, 1.323223305], [-1.276776695, -1.276776695, 1.5], [-2.5, -2.5, 1.5], [-2.5, -2.5, -1.5], [1.1, -1.1, -1.5], [1.1, -1.1, 1.323223305], [1.276776695, -1.276776695, 1.5], [2.5, -2.5, 1.5], [2.5, -2.5, -1.5]]
    bottom: [[-2.5, -2.5, -2], [-2.5, 2.5, -2], [2.5, -2.5, -2], [2.5, 2.5, -2], [-2.5, -2.5, -1.5], [-2.5, 2.5, -1.5], [2.5, -2.5, -1.5], [2.5, 2.5, -1.5]]

v0: [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]   # insertion along -z (body frame)

# The largest misalignment of each coordinate: the planar peg's theta_max = 5 deg about both tilt axes, and
# a lateral offset that keeps every bottom corner inside the chamfer's outer edge (1.2767767) at every
# orientation of the box: tilted and turned, a corner reaches 1.1653 from the axis, so 0.2767767 - 0.1653
# = 0.1115 (the planar enumeration.lateral, 0.2767767, is the same bound at zero tilt). Further out the
# part's bottom edge can rest on the rim with a vertical normal, which no admittance steers in.
misalignment:
  tilt_x_deg: 5.0
  tilt_y_deg: 5.0
  yaw_deg: 2.0
  lateral_x: 0.11
  lateral_y: 0.11

# Where insertions start: every bottom corner lands on a chamfer (the planar default: |offset| <= 0.125 at
# |tilt| <= 5 deg; here both offsets and tilts at once, so a little less of each), 0.02 above the top.
initial:
  tilt_x_deg: [-3.0, 3.0]
  tilt_y_deg: [-3.0, 3.0]
  yaw_deg: [-1.0, 1.0]
  x: [-0.08, 0.08]
  y: [-0.08, 0.08]
  height: 0.02

cut_off: 0.3   # seated when the lowest point is 0.3 above the hole bottom (R4)
