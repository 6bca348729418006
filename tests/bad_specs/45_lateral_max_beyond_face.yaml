# The peg could land on the fixture's top surface, which the generator does not model.
schema_version: 1
name: peg-wide
generator: peg_in_hole
parameters:
  lateral_max: 0.2
theta_max_deg: 5.0
