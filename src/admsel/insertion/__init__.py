"""The whole-insertion guarantee (``admsel solve SPEC --guarantee insertion``): rigid model, jams count.

The paper's guarantee (``--guarantee instant``) is instantaneous: inside the certified boxes every
feature point approaches its mated location. It does not keep the part inside the boxes, and a part
that tilts beyond them can wedge. This package certifies a whole insertion instead. The claim, proved
in docs/insertion.md: for every start in the initial set (:mod:`admsel.initial`) and any friction
coefficients ``mu_i(t) <= mu_M`` at the contacts, independently and varying in time, every motion the
rigid quasi-static model allows (sliding, sticking and jamming all considered)

1. stays in the certified set ``S``: every contact state the enumerator finds with ``|theta| <=
   Theta`` (``insertion.tilt_max_deg``), and every free pose with ``|theta| <= Theta``;
2. decreases the measure ``V = |theta| + k h`` (``h`` the height of the body origin against the
   direction of insertion, :func:`measure_for`), which bounds the tilt by ``Theta`` all the way down;
3. descends at a speed of at least ``c |v0|`` (``c = insertion.descent``), so it reaches the
   inserted depth (the states' cut-off) in bounded time, and never jams.

How each piece is certified (every row is a polynomial in A and mu_M made negative by its Bernstein
coefficients, as the Proposition rows of :mod:`admsel.conditions`):

* one-point states, for the friction coefficient ``lam`` of the state's sliding direction:
  ``cond8``: ``D(lam) = wn^T A (wn + lam wt) > 0`` (condition (8)) and ``slide``: the sliding test
  of Section II-A, ``N(lam) < 0``, both for ``lam`` in ``[-mu_M, mu_M]``: then the state's sliding
  motion is the *only* consistent one (no reverse sliding, no sticking; :func:`one_point_forms`);
  ``descent`` and ``measure``: that motion has ``dh/dt <= -c |v0|`` and ``dV/dt < 0``;
* two-point states: the one-degree-of-freedom motion has a descending direction (a geometric
  check, :func:`two_point_direction`); ``prop3``/``prop4``/``prop5`` (eq. (11): ``F2p = det(M)
  omega``) and ``cond8`` (det > 0) certify that the sliding solution moves that way, with ``|omega|``
  large enough for the descent rate, for ``(lam1, lam2)`` in ``[-mu_M, mu_M]^2`` (so no other
  sliding combination is consistent); ``phi``: its contact forces are positive (eq. (6)), so it
  exists; ``nojam``: a Farkas certificate per piece of the state (:func:`nojam_pieces`) that
  ``u = -A^-1 v0`` lies outside the composite friction cone: no jam, and no sticking contact
  (which forces ``v = 0`` in two-point contact);
* free motion: ``v = v0`` with no rotation descends and keeps the tilt (geometric).

:func:`check_insertion` samples all of this with the exact contact modes of :mod:`admsel.exact`,
independently of the rows.

The package, as the instant guarantee is split into :mod:`admsel.conditions` (rows) and
:mod:`admsel.exact` (check): :mod:`admsel.insertion.certified` (the certified set: initial set,
Theta, measure, funnel, :func:`prepare`), :mod:`admsel.insertion.rows` (the forms, the rows and the
no-jam pieces) and :mod:`admsel.insertion.check` (the sampled check). Every name is re-exported here.
"""

from __future__ import annotations

from admsel.insertion.certified import (DEFAULT_TILT_MARGIN_DEG, DEFAULT_TUBE, DEFAULT_TUBE_MARGIN_DEG, Certified,
                                        Measure, box_heights, box_landing_problems, certified_set_dict,
                                        certified_spec, corner_sets, funnel_spec, require_box_covered,
                                        initial_set, measure_for, prepare, report_initial_set, state_tilt_bound,
                                        tilt_max, tube_for)
from admsel.insertion.tube import (Tube, box_height_bounds, box_penetrated, box_two_point_cut, classify_boxes,
                                   crossing_bands, tube_spec)
from admsel.insertion.check import InsertionCheck, check_insertion
from admsel.insertion.rows import (BACKWARD, FORWARD, NoJamPiece, insertion_rows, nojam_pieces, one_point_forms,
                                   one_point_rows, two_point_direction, two_point_geometry, two_point_phi_forms,
                                   two_point_rows)

__all__ = [
    # the certified set (admsel.insertion.certified)
    "DEFAULT_TILT_MARGIN_DEG", "DEFAULT_TUBE", "DEFAULT_TUBE_MARGIN_DEG", "Certified", "Measure", "box_heights",
    "box_landing_problems", "certified_set_dict", "certified_spec", "corner_sets", "funnel_spec", "initial_set",
    "measure_for", "prepare", "require_box_covered",
    "report_initial_set", "state_tilt_bound", "tilt_max", "tube_for",
    # the tilt tube (admsel.insertion.tube)
    "Tube", "box_height_bounds", "box_penetrated", "box_two_point_cut", "classify_boxes", "crossing_bands",
    "tube_spec",
    # the sampled check (admsel.insertion.check)
    "InsertionCheck", "check_insertion",
    # the forms, the rows and the no-jam pieces (admsel.insertion.rows)
    "BACKWARD", "FORWARD", "NoJamPiece", "insertion_rows", "nojam_pieces", "one_point_forms", "one_point_rows",
    "two_point_direction", "two_point_geometry", "two_point_phi_forms", "two_point_rows",
]
