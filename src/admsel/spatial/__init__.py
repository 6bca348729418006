"""Spatial insertion (issue 21, its first step): 3-D specs, the lift of a planar law to 6x6, 3-D MuJoCo runs.

The chain, as in the plane: spec (YAML, ``dimension: 3``; :mod:`admsel.spatial.spec`) -> a 6x6
admittance (:mod:`admsel.spatial.lift`: a planar design lifted, or a remote-centre compliance) ->
insertions in MuJoCo (:mod:`admsel.spatial.mujoco3d`). Nothing here is certified: there is no
3-D quasi-static model or certificate yet (docs/spatial.md, docs/limitations.md).
"""
