# The Section VI peg, described by its geometry instead of by hand-written boxes: every contact
# state and box is derived by admsel.examples.peg_in_hole from the readings R1-R8 of peg.yaml
# (hole depth, chamfer face length, cut-off). Use it for sweeps over theta_M, where the boxes
# (the two-point states' delta ranges, the side edges' reach) must follow theta_M:
#   admsel sweep problems/peg-family.yaml --theta-max 1:15:15
# and over the lateral bound delta_M (the chamfer states' boxes follow it):
#   admsel sweep problems/peg-family.yaml --theta-max 4.6:7:7 --delta-max 0:0.1:6
#
# lateral_max (delta_M; not set here, so reading R3 holds: a bottom vertex lands anywhere on the
# chamfer face): the largest lateral offset of the peg centre from the hole axis when the peg
# first touches the fixture. With |offset| <= delta_M and |theta| <= theta_M, the bottom-left
# vertex lands on the left chamfer no further out than x = -(delta_M + cos(theta_M) + 1.5 sin(theta_M))
# and slides down the face, so the chamfer states cover only that part of each face. At
# theta_M = 5 deg a vertex stays on the face for delta_M <= 0.1498 (the whole face is reached at
# that bound, which is R3); a larger delta_M would let it land on the fixture's top surface,
# which is not modelled, and is refused. (The paper's "translational misalignment of the chamfer
# width", 0.1768, is above that bound at 5 deg.)
schema_version: 1
name: peg-family
generator: peg_in_hole
parameters:
  depth: 3.0       # R1
  chamfer: 0.25    # R2: length of the 45-degree face
  cut: 0.3         # R4
  # lateral_max: 0.1  # delta_M; absent: R3 (the whole chamfer face)
theta_max_deg: 5.0
