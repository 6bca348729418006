schema_version: 1
name: peg-neg
generator: peg_in_hole
parameters:
  lateral_max: -0.1
theta_max_deg: 5.0
