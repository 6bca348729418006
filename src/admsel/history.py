"""The trials' histories: every step of the trials an engine was asked to keep (``simulate --trajectories``).

Both engines record a :class:`History` through a :class:`Recorder`: one row per kept trial and
time step, ``(trial, t, x, y, theta, contacts, force)``. ``t`` is the simulation's time. In the
quasi-static engine that is the integrated time of the law ``v = v0 + A w`` (``t = k * step``
after k steps, the pose moving by ``step * v``; in the spec's time unit, ``v0`` per unit time);
in MuJoCo it is the simulated time (``timestep`` per ``mj_step``; a row every 20 steps and one when
the trial ends). ``contacts``: the active contacts at the row's pose (quasi-static: the contacts
of the search, at most a few; MuJoCo: its contact points on the part, a face contact being
several). ``force``: the contact force ``|f|`` of the step that ended at ``t`` (quasi-static:
``w = A^-1 (v - v0)``; MuJoCo: the constraint force through the joints; 0 at ``t = 0``).
Recording costs memory in proportion to the kept trials' steps, so an engine keeps only what it
is asked to.
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np

CSV_COLUMNS = ("trial", "t", "x", "y", "theta", "contacts", "force", "outcome")


@dataclass(frozen=True)
class History:
    """The recorded steps of the kept trials, sorted by trial then time.

    Attributes:
        trial: the trial of each row.
        t: its time (the module's docstring says what time each engine has).
        pose: ``(x, y, theta)`` of the body origin, world frame, theta in radians.
        contacts: the active contacts at that pose.
        force: the contact force of the step that ended at ``t``.
        outcomes: the outcome of every trial of the run (by trial index, kept or not).
        engine: ``quasi-static`` or ``mujoco``.
    """

    trial: np.ndarray
    t: np.ndarray
    pose: np.ndarray
    contacts: np.ndarray
    force: np.ndarray
    outcomes: tuple[str, ...]
    engine: str

    def trials(self) -> np.ndarray:
        """The kept trials, ascending."""
        return np.unique(self.trial)

    def of(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(t, pose, contacts, force)`` of trial ``k`` (empty arrays if it was not kept)."""
        lo, hi = np.searchsorted(self.trial, [k, k + 1])
        return self.t[lo:hi], self.pose[lo:hi], self.contacts[lo:hi], self.force[lo:hi]

    def csv(self, rows: int = 20_000):
        """The rows as CSV (:data:`CSV_COLUMNS`), each with its trial's outcome: text chunks of ``rows`` rows,
        the header first (so that a large history is never one string)."""
        yield ",".join(CSV_COLUMNS) + "\n"
        outcome = np.asarray(self.outcomes, dtype=object)
        for lo in range(0, len(self.t), rows):
            sl = slice(lo, lo + rows)
            buf = io.StringIO()
            for k, t, (x, y, th), c, f in zip(self.trial[sl].tolist(), self.t[sl].tolist(), self.pose[sl].tolist(),
                                             self.contacts[sl].tolist(), self.force[sl].tolist()):
                buf.write(f"{k},{t:.9g},{x:.9g},{y:.9g},{th:.9g},{c},{f:.9g},{outcome[k]}\n")
            yield buf.getvalue()

    def worst_and_typical(self, worst: int | None = None) -> tuple[int, int]:
        """Two trials to show: the worst (``worst``, e.g. the report's worst failure; default the kept
        trial that tilted most) and a typical one (the kept trial, other than the worst, whose duration
        is the median of the successes' durations, or of all if none succeeded)."""
        kept = self.trials()
        ends = np.array([self.of(int(k))[0][-1] for k in kept])
        if worst is None:
            tilt = np.zeros(len(kept))
            np.maximum.at(tilt, np.searchsorted(kept, self.trial), np.abs(self.pose[:, 2]))
            worst = int(kept[np.argmax(tilt)])
        others = kept != worst
        ok = others & (np.asarray(self.outcomes, dtype=object)[kept] == "success")
        pool = ok if ok.any() else others if others.any() else np.ones(len(kept), bool)
        cand, dur = kept[pool], ends[pool]
        return worst, int(cand[np.argsort(dur, kind="stable")[(len(dur) - 1) // 2]])


class Recorder:
    """Collects the rows of the kept trials, step by step (:meth:`add`), into a :class:`History`.

    Args:
        trials: the number of trials of the run.
        keep: the trials to keep (indices).
    """

    def __init__(self, trials: int, keep):
        self.mask = np.zeros(trials, bool)
        self.mask[np.asarray(list(keep), int)] = True
        self._chunks: list[tuple[np.ndarray, ...]] = []

    def add(self, trials: np.ndarray, t: float, poses: np.ndarray, contacts: np.ndarray, force: np.ndarray) -> None:
        """Record the rows of ``trials`` (those kept) at time ``t``.

        Args:
            trials (np.ndarray): trial indices of the rows.
            t (float): their time.
            poses (np.ndarray): their poses, (n, 3).
            contacts (np.ndarray): their active contacts, (n,).
            force (np.ndarray): their contact force, (n,).
        """
        sel = self.mask[trials]
        if sel.any():
            n = int(sel.sum())
            self._chunks.append((np.asarray(trials)[sel].astype(np.int32), np.full(n, float(t)),
                                 np.array(poses, float)[sel], np.asarray(contacts)[sel].astype(np.int32),
                                 np.asarray(force, float)[sel]))

    def done(self, outcomes, engine: str) -> History:
        """The history, sorted by trial then time.

        Args:
            outcomes (Sequence[str]): the outcome of every trial.
            engine (str): the engine's name.

        Returns:
            The :class:`History`.
        """
        if self._chunks:
            trial, t, pose, contacts, force = (np.concatenate(x) for x in zip(*self._chunks))
        else:
            trial, t, pose, contacts, force = (np.zeros(0, np.int32), np.zeros(0), np.zeros((0, 3)),
                                               np.zeros(0, np.int32), np.zeros(0))
        order = np.lexsort((t, trial))
        return History(trial[order], t[order], pose[order], contacts[order], force[order],
                       tuple(str(o) for o in outcomes), engine)
