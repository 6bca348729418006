"""The seam every guarantee plugs into: what it certifies, its rows, its solve, its check, its report keys.

A guarantee is a small frozen object, and it is also the API's option object::

    admsel.load("problems/peg.yaml").solve(guarantee=admsel.Instant(no_jam=True))

* :class:`Instant`: the paper's guarantee (every feature point approaches its mated location at
  every configuration of the states' boxes), with the sound conditions of :mod:`admsel.conditions`;
  ``no_jam=True`` adds the sampled no-jam certificate (the rigid model, jams counted).
* :class:`Insertion`: the whole insertion from the spec's initial set (:mod:`admsel.insertion`).
* :class:`Printed`: the paper's conditions as printed (:mod:`admsel.printed`), with its readings.

The solve skeleton (:func:`admsel.pipeline.run_solve`) asks the guarantee to :meth:`~Guarantee.build`
its rows, to :meth:`~Guarantee.solve` them (default: the IPOPT multistart), to
:meth:`~Guarantee.check` the answer against the exact motion, and for the report keys that are its
own; the rest of the report (header, versions, optimum keys, warnings, and the rule that a violated
certificate is never reported as optimal) is the skeleton's, once for every guarantee. Verify
(:meth:`~Guarantee.verify`), sweep and bound use the same objects.
"""

from __future__ import annotations

from admsel.errors import UsageError
from admsel.guarantee.base import Built, Check, Guarantee, Settings, geo_warnings, verify_instant
from admsel.guarantee.insertion import INSERTION_CHECKS, Insertion
from admsel.guarantee.instant import Instant
from admsel.guarantee.printed import PRINTED_READINGS, Printed, printed_paper, printed_repair

__all__ = ["INSERTION_CHECKS", "PRINTED_READINGS", "Built", "Check", "Guarantee", "Insertion", "Instant",
           "Printed", "Settings", "as_guarantee", "from_flags", "geo_warnings", "printed_paper", "printed_repair",
           "verify_instant"]


def as_guarantee(g: Guarantee | str | None) -> Guarantee:
    """A guarantee object from itself, ``"instant"``, ``"insertion"``, ``"printed"`` or None (instant).

    Args:
        g: the guarantee, its name or None.

    Returns:
        The guarantee (a name gives its defaults).

    Raises:
        UsageError: an unknown name or type.
    """
    if g is None:
        return Instant()
    if isinstance(g, Guarantee):
        return g
    named = {"instant": Instant, "insertion": Insertion, "printed": Printed}
    if isinstance(g, str) and g in named:
        return named[g]()
    raise UsageError(f"guarantee {g!r}: expected 'instant', 'insertion', 'printed' or an admsel.Instant(), "
                     "admsel.Insertion() or admsel.Printed()")


PRINTED_ONLY = "the paper's pipeline is the instant guarantee under the sliding model, solved with IPOPT"


def from_flags(guarantee: str = "instant", *, no_jam: bool = False, no_jam_grid: int = 5,
               tilt_max: float | None = None, conditions: str = "sound", f2p: str | None = None,
               rule29: str | None = None, repair: str | None = None, solver: str = "ipopt",
               funnel: str | None = None) -> Guarantee:
    """The guarantee that the command line's flags describe; every rule about which flags go together.

    ``--conditions printed`` gives :class:`Printed` (only with the instant guarantee, without
    ``--no-jam``, ``--tilt-max`` or ``--solver sqp``); ``--guarantee insertion`` gives
    :class:`Insertion` (without ``--no-jam``); else :class:`Instant`.

    Args:
        guarantee: ``--guarantee`` (``instant`` or ``insertion``).
        no_jam: ``--no-jam``.
        no_jam_grid: ``--no-jam-grid``.
        tilt_max: ``--tilt-max``, Theta in degrees (insertion only; None: the spec's).
        conditions: ``--conditions`` (``sound`` or ``printed``).
        f2p: ``--printed-f2p`` (None: not given).
        rule29: ``--printed-29`` (None: not given).
        repair: ``--printed-repair`` (None: not given).
        solver: ``--solver``.
        funnel: ``--funnel`` (``tube`` or ``measure``; insertion only; None: the spec's).

    Returns:
        The guarantee object.

    Raises:
        UsageError: flags that cannot go together, named as the user wrote them.
    """
    given = [flag for flag, v, default in (("--printed-f2p", f2p, "eq13"), ("--printed-29", rule29, "point"),
                                           ("--printed-repair", repair, "none")) if v not in (None, default)]
    if conditions not in ("sound", "printed"):
        raise UsageError(f"--conditions {conditions}: expected sound or printed")
    if conditions != "printed" and given:
        raise UsageError(f"{given[0]}: only with --conditions printed")
    if conditions == "printed":
        bad = ("--guarantee insertion" if guarantee != "instant" else "--no-jam" if no_jam
               else "--solver sqp" if solver != "ipopt" else None)
        if bad:
            raise UsageError(f"{bad}: not with --conditions printed ({PRINTED_ONLY})")
        if tilt_max is not None or funnel is not None:
            raise UsageError(f"{'--tilt-max' if tilt_max is not None else '--funnel'}: only with --guarantee insertion")
        return Printed(f2p or "eq13", rule29 or "point", repair or "none")
    if guarantee == "insertion":
        if no_jam:
            raise UsageError("--no-jam: the insertion guarantee certifies no jam itself, over every two-point state "
                             "(drop --no-jam)")
        return Insertion(tilt_max, funnel)
    if guarantee != "instant":
        raise UsageError(f"--guarantee {guarantee}: expected instant or insertion")
    if tilt_max is not None or funnel is not None:
        raise UsageError(f"{'--tilt-max' if tilt_max is not None else '--funnel'}: only with --guarantee insertion")
    return Instant(no_jam, no_jam_grid)
