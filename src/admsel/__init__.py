"""admsel: admittance control laws for force-guided assembly that are guaranteed, not tuned.

Huang & Schimmels, "Admittance Selection for Force-guided Assembly of Polygonal Parts Despite
Friction", IEEE Trans. Robotics 20(5), 2004, with every printed condition replaced by a sound one,
and a whole-insertion guarantee beside the paper's instantaneous one.

The pipeline, once::

    spec (YAML) --load--> Problem --solve--> Result (the JSON report)

* :func:`load` validates a spec (:mod:`admsel.spec`) into an immutable :class:`Problem`. It never
  enumerates: ``contact_states: auto`` is expanded by :meth:`Problem.expanded`
  (:mod:`admsel.enumerate`), which the methods below call when they need the states.
* :meth:`Problem.solve` (:mod:`admsel.pipeline`): the conditions as Bernstein certificate rows
  (:mod:`admsel.conditions`, Propositions 1-5 and (8); or :mod:`admsel.insertion` for
  ``guarantee="insertion"``), the NLP (:mod:`admsel.nlp`: CasADi, ``A = L L^T``, trace 1), IPOPT's
  multistart with every answer re-checked in numpy (:mod:`admsel.solve`), the exact conditions
  sampled (:mod:`admsel.exact`), the optimum read as a device (:mod:`admsel.device`), the report
  (:mod:`admsel.report`).
* Beside it: :meth:`Problem.verify` (:mod:`admsel.verify`), :meth:`Problem.bound`
  (:mod:`admsel.bound`), :meth:`Problem.sweep` (:mod:`admsel.sweep`), :meth:`Problem.simulate`
  (:mod:`admsel.simulate`; ``engine="mujoco"``: :mod:`admsel.mujoco_engine`),
  :meth:`Problem.enumerate`, :meth:`Problem.show` (:mod:`admsel.show`, :mod:`admsel.plot`),
  :meth:`Problem.mjcf`.

Example::

    import admsel
    p = admsel.load("problems/peg.yaml")
    r = p.solve()                       # the paper's guarantee; guarantee="insertion" for whole insertions
    print(r.status, r.mu_M)             # optimal 1.843285...
    r.write("results/peg.json")

Errors are typed: :class:`SpecError` (file and field), :class:`ConditionError` (a state that can
never be certified), :class:`SolveError` (the solver failed); the CLI maps them to its exit codes.
"""

__version__ = "0.1.0"

from admsel.api import (ComplianceCentre, ConditionError, InitialSet, Problem, Report, Result,  # noqa: E402
                        Simulation, SolveError, SpecError, Sweep, Verification, compliance_centre, from_document,
                        load, rcc, read_report, write_json)
from admsel.examples import peg_in_hole  # noqa: E402
from admsel.mujoco_engine import MujocoSettings  # noqa: E402

__all__ = ["ComplianceCentre", "ConditionError", "InitialSet", "MujocoSettings", "Problem", "Report", "Result",
           "Simulation", "SolveError", "SpecError", "Sweep", "Verification", "__version__", "compliance_centre",
           "from_document", "load", "peg_in_hole", "rcc", "read_report", "write_json"]
