# The Section VI peg, described by its geometry instead of by hand-written boxes: every contact
# state and box is derived by admsel.examples.peg_in_hole from the readings R1-R8 of peg.yaml
# (hole depth, chamfer face length, cut-off). Use it for sweeps over theta_M, where the boxes
# (the two-point states' delta ranges, the side edges' reach) must follow theta_M:
#   admsel sweep problems/peg-family.yaml --theta-max 1:15:15
schema_version: 1
name: peg-family
generator: peg_in_hole
parameters:
  depth: 3.0       # R1
  chamfer: 0.25    # R2: length of the 45-degree face
  cut: 0.3         # R4
theta_max_deg: 5.0
