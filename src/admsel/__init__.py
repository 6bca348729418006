"""admsel: admittance control laws for force-guided assembly that are guaranteed, not tuned.

Huang & Schimmels, "Admittance Selection for Force-guided Assembly of Polygonal Parts Despite
Friction", IEEE Trans. Robotics 20(5), 2004, with every printed condition replaced by a sound one,
and a whole-insertion guarantee beside the paper's instantaneous one.

The pipeline, once::

    spec (YAML) --load--> Problem --solve(guarantee)--> Result (the JSON report)

* :func:`load` validates a spec (:mod:`admsel.spec`) into an immutable :class:`Problem`. It never
  enumerates: ``contact_states: auto`` is expanded by :meth:`Problem.expanded`
  (:mod:`admsel.enumerate`), which the methods below call when they need the states.
* A guarantee (:mod:`admsel.guarantee`: :class:`Instant`, :class:`Insertion`, :class:`Printed`)
  knows its rows (:mod:`admsel.conditions`, :mod:`admsel.insertion`, :mod:`admsel.printed`, all on
  the row algebra of :mod:`admsel.rows`), its solve and its exact check (:mod:`admsel.exact`).
* :meth:`Problem.solve` runs the one skeleton (:mod:`admsel.pipeline`): the NLP (:mod:`admsel.nlp`:
  CasADi, ``A = L L^T``, trace 1), IPOPT's multistart with every answer re-checked in numpy
  (:mod:`admsel.solve`), the exact check, the optimum read as a device (:mod:`admsel.device`), the
  report keys (:mod:`admsel.report`; files: :mod:`admsel.files`; summaries: :mod:`admsel.summaries`).
* Beside it: :meth:`Problem.verify` and :func:`verify`, :meth:`Problem.bound` (:mod:`admsel.bound`),
  :meth:`Problem.sweep` (:mod:`admsel.sweep`), :meth:`Problem.simulate` (:mod:`admsel.simulate`;
  ``engine="mujoco"``: :mod:`admsel.mujoco_engine`), :meth:`Problem.enumerate`, :meth:`Problem.show`
  (:mod:`admsel.show`, :mod:`admsel.plot`), :meth:`Problem.mjcf`.

Example::

    import admsel
    p = admsel.load("problems/peg.yaml")
    r = p.solve()                       # the paper's guarantee; guarantee=admsel.Insertion() for whole insertions
    print(r.status, r.mu_M)             # optimal 1.843285...
    r.write("results/peg.json")

Errors are typed (:mod:`admsel.errors`): :class:`SpecError` (file and field), :class:`UsageError`
(arguments), :class:`ConditionError` (a state that can never be certified), :class:`SolveError`
(the solver failed), :class:`MissingExtra` (an optional dependency); the CLI maps them to its exit
codes.
"""

from admsel.version import __version__
from admsel import summaries
from admsel.api import (Bound, ComplianceCenter, Front, Problem, Report, Result, Simulation, Sweep, Verification,
                        check_extra, check_output_path, compliance_center, condition_number, from_document, load, rcc,
                        read_report, verify)
from admsel.device import ComplianceCentre, compliance_centre  # noqa: F401 (the first API's spellings)
from admsel.errors import ConditionError, MissingExtra, SolveError, SpecError, UsageError
from admsel.examples import example_names, example_text, peg_in_hole
from admsel.files import write_json, write_text
from admsel.guarantee import Guarantee, Insertion, Instant, Printed, from_flags
from admsel.initial import InitialSet
from admsel.mujoco_engine import MujocoSettings
from admsel.paper import PAPER_A, PAPER_MU, PAPER_ROWS
from admsel.spatial.api import (SpatialSimulation, SpatialSolve, dimension_of, mjcf_spatial_text, simulate_spatial,
                                solve_spatial, spatial_matrix, verify_spatial)
from admsel.spatial.lift import lift_planar, rcc_spatial
from admsel.spatial.spec import load_spatial

__all__ = ["Bound", "ComplianceCenter", "ConditionError", "Front", "Guarantee", "InitialSet", "Insertion", "Instant",
           "MissingExtra", "MujocoSettings", "PAPER_A", "PAPER_MU", "PAPER_ROWS", "Printed", "Problem", "Report",
           "Result", "Simulation", "SolveError", "SpecError", "Sweep", "UsageError", "Verification", "__version__",
           "check_extra", "check_output_path", "compliance_center", "condition_number", "example_names",
           "example_text", "from_document", "from_flags", "load", "peg_in_hole",
           "rcc",
           "read_report",
           # spatial (issue 21, first step: docs/spatial.md)
           "SpatialSimulation", "SpatialSolve", "dimension_of", "lift_planar", "load_spatial", "mjcf_spatial_text",
           "rcc_spatial", "simulate_spatial", "solve_spatial", "spatial_matrix", "verify_spatial",
           "summaries", "verify", "write_json", "write_text"]
