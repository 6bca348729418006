"""The paper's conditions as printed: Propositions 1-3 and (8), row for row (``--conditions printed``).

admsel's own rows (:mod:`admsel.conditions`) replace the printed last steps by sound Bernstein
certificates. This module builds the printed ones, so that the published pipeline can be run and
its faults seen: Proposition 1 with (17) and (29) from (22)-(28); Proposition 2 with (36)-(41)
from (33)-(35); Proposition 3 with (19), (53) from the bounds (48)-(52), and the case split
(55)-(57) from (54); F2p from the printed (13) or, as an option, from eq. (11); condition (8) at
the same boundary configurations and friction extremes.

**How a printed condition becomes a row.** The printed conditions are built of ``max``, ``min``
and ``|.|`` of terms that are polynomials in (A, mu_M) (the sign rules "replace cos by 1 if
a_i > 0, by cos theta_M if a_i < 0" are such maxima). Each printed inequality is an expression
tree (:class:`Lin`, :class:`Sum`, :class:`Max`, :class:`Min`, :class:`Abs`, :class:`MulMu`) over
linear forms in the monomial vector ``z(A, mu_M)`` of :mod:`admsel.conditions`; it must be
negative. At a given point the tree evaluates to its printed value *and* to the linear form that
attains it (the active branch of every max, min and abs): :meth:`PrintedRow.evaluate`. That form
is a row of the same kind as the sound ones (:class:`admsel.conditions.RowBlock`), so the NLP,
IPOPT and the numpy re-check are unchanged; the solve (:func:`admsel.solve.solve_branches`)
re-selects the branches at IPOPT's answer and solves again until they no longer change, and the
answer is re-checked by evaluating every tree with numpy. Where a max sits on the side that must
be small (``max(...) < 0``) the printed condition is a conjunction and the active branch is the
binding one; where a min or an abs sits on the side that must be large ((29)'s ``s0``, (53)'s
``|q_m0|``) it is a disjunction, which no finite set of smooth rows states exactly: the active
branch is the branch the paper's own evaluation takes at that A.

**Readings** (the text leaves them open; each is named in the report):

* P1 local boxes: each state's (sub-)box is centred on its own origin, ``theta = theta_c +
  theta'``, ``delta = delta_c + u`` with ``|theta'| <= theta_M``, ``|u| <= delta_M`` (Section
  III-D: "transformed to be centered about a local origin"). The printed formulas are in
  ``theta'`` and ``u``.
* P2 (29) is imposed per boundary point: at each of the 8 points (F0 or FM, ``theta' = +-theta_M``,
  mu = 0 or mu_M) ``|f0| / (max_i |f_i| + |f0|) > delta_M``, each f_i with the f_0 of the same F
  (``rule29="point"``: 8 inequalities per feature point, the paper's count of Section VI, whose
  8 are "four configuration extremals [+-delta_M, +-theta_M] and two extremal coefficients of
  friction"; (29) does not depend on delta, so F0/FM stands for the delta pair);
  ``rule29="global"`` takes ``s0``, ``sM`` over all 8 points as (27)-(28) define them (1
  inequality per feature point).
* P3 the printed F2p < 0 of (64) is read as ``-sigma F2p < 0``, sigma the state's error-reducing
  sense of rotation (the spec's ``rotation``): the peg's two mirrored two-point states need
  opposite senses. Contact 1 is the {v-e} contact and contact 2 the {e-v} one, as in Section V-A
  (the printed (13) is not symmetric in the two).
* P4 Proposition 1's "(2) at (0, 0)" and Proposition 3's "(19) at a configuration" are imposed at
  the box centre at every friction extreme the proposition uses.
* P5 condition (8) ("used as an optimisation constraint", Section VII) is imposed at the same
  boundary configurations and friction extremes as the proposition of the state (at mu = 0 it
  holds for every positive definite A).
* P6 on the edges L3 and L4 of the friction box, the mu coefficient of (57) (``h4 + mu_M h2``,
  ``h5 + mu_M h2``) is bounded through the set S as one (48)-form ("the same process").
* P7 the boxes are the spec's: its theta and delta ranges per state (for the peg, the readings
  R1-R7 of problems/peg.yaml; ``--set two_point_delta_box=paper`` gives Section VI's width-1 box).

What is not built: Propositions 4 and 5 ({e-v, e-v}, {v-e, v-e}; the peg problems have none) and
the definite cases (55), (56) of the case split, whose rows are of degree 4 in A: a state whose
F2p Hessian in (mu1, mu2) can be definite raises :class:`PrintedError`. For the printed (13) in the
peg's states the mu1^2 term vanishes (its factor ``wn2 . v0`` is 0: v0 is parallel to the side
edge of the {e-v} contact), so the Hessian is indefinite and
(57) applies; with eq. (11) F2p is bilinear, every edge of the friction box carries a linear
function and (57) holds identically.

The small functions at the end (:func:`cond29_lhs`, :func:`p_i2_printed`, :func:`cond56`) are the
printed formulas on plain numbers, which the tests use to show where each one fails.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product

import numpy as np

from admsel import bernstein as bz
from admsel.conditions import f1p_forms
from admsel.geometry import wrenches
from admsel.rows import K, SL_A, SL_AA, SL_MU2AA, SL_MUA, SL_MUAA, lin, quad
from admsel.spec import Spec, StateSpec

FIT_TOL = 1e-9  # relative residual of an exact basis fit (the basis spans the function)
ZERO_TOL = 1e-12  # a coefficient form this small (relative to the problem) is structurally zero
F2P_FORMS = ("eq13", "eq11")
RULES_29 = ("point", "global")


class PrintedError(ValueError):
    """A state for which the printed pipeline is not built (Propositions 4, 5; cases (55), (56))."""


# --------------------------------------------------------------------------------------------
# Expression trees over linear forms in z(A, mu_M)


class Expr:
    """A printed quantity: :meth:`evaluate` gives its value at ``z`` and the linear form attaining it."""

    def evaluate(self, z: np.ndarray) -> tuple[float, np.ndarray]:
        raise NotImplementedError

    def zero(self) -> bool:
        """Structurally zero (every leaf form is zero)."""
        raise NotImplementedError


@dataclass(frozen=True)
class Lin(Expr):
    """A linear form ``form . z``."""

    form: np.ndarray

    def evaluate(self, z):
        return float(self.form @ z), self.form

    def zero(self):
        return not np.any(self.form)


@dataclass(frozen=True)
class Sum(Expr):
    """``sum_i c_i e_i`` (weights default to 1)."""

    terms: tuple[Expr, ...]
    weights: tuple[float, ...] | None = None

    def evaluate(self, z):
        w = self.weights or (1.0,) * len(self.terms)
        vals = [t.evaluate(z) for t in self.terms]
        return float(sum(c * v for c, (v, _) in zip(w, vals))), sum(c * f for c, (_, f) in zip(w, vals))

    def zero(self):
        w = self.weights or (1.0,) * len(self.terms)
        return all(t.zero() or c == 0 for c, t in zip(w, self.terms))


@dataclass(frozen=True)
class Max(Expr):
    """``max_i e_i``; the first maximiser is the active branch (deterministic)."""

    terms: tuple[Expr, ...]

    def evaluate(self, z):
        vals = [t.evaluate(z) for t in self.terms]
        k = int(np.argmax([v for v, _ in vals]))
        return vals[k]

    def zero(self):
        return all(t.zero() for t in self.terms)


@dataclass(frozen=True)
class Min(Expr):
    """``min_i e_i``; the first minimiser is the active branch."""

    terms: tuple[Expr, ...]

    def evaluate(self, z):
        vals = [t.evaluate(z) for t in self.terms]
        k = int(np.argmin([v for v, _ in vals]))
        return vals[k]

    def zero(self):
        return all(t.zero() for t in self.terms)


@dataclass(frozen=True)
class Abs(Expr):
    """``|e|``; the branch is the sign of ``e`` (``+e`` at 0)."""

    term: Expr

    def evaluate(self, z):
        v, f = self.term.evaluate(z)
        return (v, f) if v >= 0 else (-v, -f)

    def zero(self):
        return self.term.zero()


def times_mu(form: np.ndarray) -> np.ndarray:
    """The form of ``mu_M * (form . z)`` for a form without a ``mu^2`` part (slots shift by one power)."""
    if np.any(form[SL_MU2AA]) or np.any(form[SL_MUA]):
        raise ValueError("times_mu: the form already has the highest power of mu in its slot")
    out = np.zeros(K)
    out[SL_MUA] = form[SL_A]
    out[SL_MUAA] = form[SL_AA]
    out[SL_MU2AA] = form[SL_MUAA]
    return out


@dataclass(frozen=True)
class MulMu(Expr):
    """``mu_M * e`` with ``mu_M >= 0``: the active branch of ``e`` is unchanged by the factor."""

    term: Expr

    def evaluate(self, z):
        v, f = self.term.evaluate(z)
        return float(times_mu(f) @ z), times_mu(f)

    def zero(self):
        return self.term.zero()


def z_form(a=None, mua=None, aa=None, muaa=None, mu2aa=None) -> np.ndarray:
    """A form over ``z = [a, mu a, aa, mu aa, mu^2 aa]`` from its parts (missing parts are 0)."""
    f = np.zeros(K)
    for sl, part in ((SL_A, a), (SL_MUA, mua), (SL_AA, aa), (SL_MUAA, muaa), (SL_MU2AA, mu2aa)):
        if part is not None:
            f[sl] = part
    return f


# --------------------------------------------------------------------------------------------
# Printed rows


@dataclass(frozen=True)
class PrintedRow:
    """One printed inequality ``expr < 0``.

    ``equation`` is the paper's number ("(29)", "(36)", ...); ``config`` names the boundary
    configuration, ``friction`` the friction extreme; ``never`` says why the inequality can never
    hold whatever A (e.g. (29) with ``delta_M >= 1``), else None.
    """

    label: str
    family: str
    state: str
    equation: str
    feature: str
    config: str
    friction: str
    expr: Expr = field(repr=False)
    never: str | None = None

    def evaluate(self, z: np.ndarray) -> tuple[float, np.ndarray]:
        """The printed value and the active-branch form (``value = form . z``)."""
        return self.expr.evaluate(z)


# Conjunctive expansions per printed inequality beyond which the active branch is used. Small is
# fast and loses nothing: the branch rounds of :func:`admsel.solve.solve_branches` settle on the
# same local optima at every cap (peg, repaired, 8 starts: 0.5157, 0.6097, 0.6105, 0.8780 at caps
# 2, 8 and 32), while the NLP grows from 456 rows at 2 to 1,464 at 8 and 4,520 at 32, and the
# solve from 6 s to 15 s and 90 s (benchmarks/printed.py).
EXPAND_CAP = 2


def bound_forms(e: Expr, z: np.ndarray, upper: bool = True, cap: int = EXPAND_CAP) -> list[np.ndarray]:
    """Linear forms that bound ``e`` from above (``upper``) or below, exactly where the printed max/min allow.

    ``upper``: forms ``F`` with ``e(z') <= max_F f . z'`` for every ``z'`` (so ``f . z' < 0`` for every
    ``f`` implies ``e(z') < 0``), where ``e`` is a max (a conjunction: every child's forms) or an
    ``|.|`` (both signs); where ``e`` is a min, the branch active at ``z`` is taken (a disjunction:
    any one child bounds it from above). ``upper=False`` is the mirror image. A sum combines its
    terms' forms (by the sign of each weight), so the count multiplies; past ``cap`` forms the node
    is replaced by its active form at ``z`` (which bounds it only near ``z``; the solve then
    re-selects). The numpy re-check never depends on this: it evaluates the trees themselves.
    """
    if isinstance(e, Lin):
        return [e.form]
    if isinstance(e, MulMu):
        return [times_mu(f) for f in bound_forms(e.term, z, upper, cap)]
    if isinstance(e, Abs):
        if upper:
            out = bound_forms(e.term, z, True, cap) + [-f for f in bound_forms(e.term, z, False, cap)]
        else:
            v, _ = e.term.evaluate(z)
            out = bound_forms(e.term, z, False, cap) if v >= 0 else [-f for f in bound_forms(e.term, z, True, cap)]
    elif isinstance(e, (Max, Min)):
        conj = isinstance(e, Max) == upper
        if conj:
            out = [f for t in e.terms for f in bound_forms(t, z, upper, cap)]
        else:
            vals = [t.evaluate(z)[0] for t in e.terms]
            k = int(np.argmax(vals) if isinstance(e, Max) else np.argmin(vals))
            out = bound_forms(e.terms[k], z, upper, cap)
    elif isinstance(e, Sum):
        w = e.weights or (1.0,) * len(e.terms)
        out = [np.zeros(K)]
        for c, term in zip(w, e.terms):
            if c == 0:
                continue
            fs = bound_forms(term, z, upper if c > 0 else not upper, cap)
            out = [o + c * f for o in out for f in fs]
            if len(out) > cap:
                break
    else:
        raise TypeError(type(e))
    if len(out) > cap:
        return [e.evaluate(z)[1]]
    # identical forms are one row
    uniq = {np.round(f, 14).tobytes(): f for f in out}
    return list(uniq.values())


def expanded_forms(rows: list["PrintedRow"], z: np.ndarray, cap: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The NLP rows at ``z``: every printed inequality's :func:`bound_forms`, normalised; and each row's owner."""
    forms, owner = [], []
    for i, r in enumerate(rows):
        for f in bound_forms(r.expr, z, cap=EXPAND_CAP if cap is None else cap):
            s = float(np.max(np.abs(f)))
            forms.append(f / s if s > 0 else f)
            owner.append(i)
    return np.array(forms).reshape(len(forms), K), np.array(owner, int)


def active_forms(rows: list[PrintedRow], z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """At ``z``: the printed values, the active forms (one row each) and each form's scale.

    Rows are normalised like the sound ones: divided by their largest coefficient.
    """
    vals, forms = zip(*(r.evaluate(z) for r in rows)) if rows else ((), ())
    c = np.array(forms).reshape(len(rows), K)
    s = np.max(np.abs(c), axis=1) if rows else np.zeros(0)
    s = np.where(s > 0, s, 1.0)
    return np.array(vals, float), c / s[:, None], s


def printed_values(rows: list[PrintedRow], z: np.ndarray) -> np.ndarray:
    """Every printed inequality at ``z``, normalised by its active form's scale (each must be < 0)."""
    vals, _, s = active_forms(rows, z)
    return vals / s


# --------------------------------------------------------------------------------------------
# Local boxes and exact basis fits


def local_boxes(state: StateSpec) -> list[tuple[str, tuple[float, float], list[tuple[float, float]]]]:
    """The (sub-)boxes of a state as ``(tag, (theta_c, theta_M), [(delta_c, delta_M), ...])`` (reading P1).

    With ``options.theta_sub_boxes`` / ``delta_sub_boxes`` > 1 every sub-box is a box of its own
    (the repair the text allows for (29) when ``delta_M >= 1``).
    """
    out = []
    tsubs = bz.split(*state.theta, state.theta_sub_boxes)
    dsubs = [bz.split(*c.delta, state.delta_sub_boxes) for c in state.contacts]
    for ti, tb in enumerate(tsubs):
        for di in product(*[range(len(x)) for x in dsubs]):
            tag = f"t{ti}" + "".join(f"d{k}" for k in di)
            dbs = [dsubs[c][k] for c, k in enumerate(di)]
            out.append((tag, (0.5 * (tb[0] + tb[1]), 0.5 * (tb[1] - tb[0])),
                        [(0.5 * (lo + hi), 0.5 * (hi - lo)) for lo, hi in dbs]))
    return out


def fit_basis(values: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """Coefficients ``C`` with ``values = basis @ C`` exactly (least squares, residual checked).

    ``values``: (n_samples, m) forms; ``basis``: (n_samples, n_basis). Raises if the basis does not
    span the samples (the function is not of the printed form).
    """
    coef, *_ = np.linalg.lstsq(basis, values, rcond=None)
    resid = np.max(np.abs(basis @ coef - values))
    scale = max(1.0, float(np.max(np.abs(values))))
    if resid > FIT_TOL * scale:
        raise ValueError(f"basis fit residual {resid:.2e}: the function is not of the printed form")
    coef[np.abs(coef) < ZERO_TOL * scale] = 0.0
    return coef


# --------------------------------------------------------------------------------------------
# Proposition 1: {e-v}, (22)-(29)


def ev_coefficients(contact, theta_c: float, delta_c: float, mu_unit: float, v0, feats) -> np.ndarray:
    """The coefficients ``(a_i, b_i, c_i)`` of ``f_i = a_i cos + b_i sin + c_i`` (23) of F1p (22).

    F1p of (10) for an {e-v} contact, at ``theta = theta_c + theta'`` and ``delta = delta_c + u``,
    is a cubic in ``u`` whose coefficients are of the form (23) in ``theta'``. Returns forms over
    the 6 entries of A, shape (n_features, 4 (power of u), 3 (cos, sin, 1), 6), for friction
    ``mu_unit`` (0 or 1; F1p is affine in mu).
    """
    th = np.linspace(-0.6, 0.6, 7)
    u = np.linspace(-1.0, 1.0, 6)
    tg, ug = np.meshgrid(th, u, indexing="ij")
    f1 = f1p_forms(contact, theta_c + tg, delta_c + ug, mu_unit, v0, feats)[0]  # (7, 6, nf, 6)
    trig = np.stack([np.cos(tg), np.sin(tg), np.ones_like(tg)], -1)  # (7, 6, 3)
    powers = np.stack([ug ** k for k in range(4)], -1)  # (7, 6, 4)
    basis = (powers[..., :, None] * trig[..., None, :]).reshape(-1, 12)
    nf = f1.shape[-2]
    coef = fit_basis(f1.reshape(-1, nf * 6), basis)  # (12, nf*6)
    return coef.reshape(4, 3, nf, 6).transpose(2, 0, 1, 3)


def cond29_rows(state: str, feature: str, tag: str, c0: np.ndarray, c1: np.ndarray, theta_m: float,
                delta_m: float, rule: str = "point") -> list[PrintedRow]:
    """(24)-(29) for one feature point: the root bound of F0 and FM at the boundary points.

    ``c0``, ``c1``: :func:`ev_coefficients` of one feature at mu = 0 and the mu slope, (4, 3, 6).
    ``f_i^0 = (a_i + c_i) + b_i sin theta'`` and ``f_i^M = a_i cos theta_M + b_i sin theta' + c_i``
    (the coefficients of F0, FM of (24)-(25)) at ``theta' = +-theta_M`` and mu = 0, mu_M: 8 points k.
    ``rule="point"`` (reading P2): at each k, ``delta_M max_i |f_i^k| - (1 - delta_M) |f0^k| < 0``
    (that is ``|f0| / (max_i |f_i| + |f0|) > delta_M``, (29) with (27)-(28) at one point);
    ``"global"``: ``delta_M s_M - (1 - delta_M) s_0 < 0`` with ``s_M = max_{i,k} |f_i^k|`` (27) and
    ``s_0 = min_k |f_0^k|`` (28). With ``delta_M >= 1`` neither can hold (``never`` is set).
    """
    kap, s = np.cos(theta_m), np.sin(theta_m)
    pts = {}
    for fm, sgn, mu in product(("F0", "FM"), (1, -1), ("0", "M")):
        f = []
        for i in range(4):
            a, b, c = c0[i]
            da, db, dc = c1[i]
            ca_ = 1.0 if fm == "F0" else kap
            base = ca_ * a + sgn * s * b + c
            slope = ca_ * da + sgn * s * db + dc
            f.append(Lin(z_form(a=base, mua=slope if mu == "M" else None)))
        pts[f"{fm},theta'={'+' if sgn > 0 else '-'}M", mu] = f
    never = (f"delta_M = {delta_m:.4g} >= 1: s0/(sM + s0) < 1 can never exceed it"
             if delta_m >= 1.0 else None)
    rows = []
    if rule == "point":
        for (cfg, mu), f in pts.items():
            e = Sum((Max(tuple(Abs(x) for x in f[1:])), Abs(f[0])), (delta_m, -(1.0 - delta_m)))
            rows.append(PrintedRow(f"prop1|{state}|{feature}|{tag}|(29) {cfg}|mu={mu}", "prop1", state, "(29)",
                                   feature, cfg, f"mu={mu}", e, never))
    else:
        s_m = Max(tuple(Abs(x) for f in pts.values() for x in f[1:]))
        s_0 = Min(tuple(Abs(f[0]) for f in pts.values()))
        e = Sum((s_m, s_0), (delta_m, -(1.0 - delta_m)))
        rows.append(PrintedRow(f"prop1|{state}|{feature}|{tag}|(29) all points|mu=0,M", "prop1", state, "(29)",
                               feature, "all boundary points", "mu=0,M", e, never))
    return rows


def prop1_printed(spec: Spec, state: StateSpec, rule29: str = "point") -> list[PrintedRow]:
    """Proposition 1 as printed, per (sub-)box and feature point: (17) at the centre, (29), and (8).

    (17): ``F1p(0, 0) = a_0 + c_0 < 0`` (the u^0 coefficient at ``theta' = 0``) at mu = 0 and mu_M
    (reading P4). (8): ``D = wn^T A (wn + mu wt) > 0`` at ``u = +-delta_M`` and mu_M (D does not
    depend on theta for an {e-v} contact).
    """
    contact = spec.contact(state, state.contacts[0])
    v0, feats = np.array(spec.v0), spec.features()
    rows: list[PrintedRow] = []
    for tag, (tc, tm), [(dc, dm)] in local_boxes(state):
        c0 = ev_coefficients(contact, tc, dc, 0.0, v0, feats)
        c1 = ev_coefficients(contact, tc, dc, 1.0, v0, feats) - c0
        for k, name in enumerate(spec.feature_points):
            centre0, centre1 = c0[k, 0, 0] + c0[k, 0, 2], c1[k, 0, 0] + c1[k, 0, 2]
            for mu in ("0", "M"):
                e = Lin(z_form(a=centre0, mua=centre1 if mu == "M" else None))
                rows.append(PrintedRow(f"prop1|{state.name}|{name}|{tag}|(17) centre|mu={mu}", "prop1",
                                       state.name, "(17)", name, "centre", f"mu={mu}", e))
            rows += cond29_rows(state.name, name, tag, c0[k], c1[k], tm, dm, rule29)
        rows += _cond8_one_point(state, contact, tag, [(tc, 0.0)], [(dc - dm, "u=-M"), (dc + dm, "u=+M")], v0,
                                 feats)
    return rows


def _cond8_one_point(state, contact, tag, thetas, deltas, v0, feats) -> list[PrintedRow]:
    """(8) for a one-point state: ``-D < 0`` at the given boundary configurations and mu_M."""
    rows = []
    for (th, tname), (d, dname) in product(thetas, deltas):
        d0 = f1p_forms(contact, np.array(th), np.array(d), 0.0, v0, feats)[1]
        d1 = f1p_forms(contact, np.array(th), np.array(d), 1.0, v0, feats)[1] - d0
        cfg = ",".join(x for x in (tname, dname) if x)
        rows.append(PrintedRow(f"cond8|{state.name}|-|{tag}|(8) {cfg}|mu=M", "cond8", state.name, "(8)", "-",
                               cfg, "mu=M", Lin(z_form(a=-d0, mua=-d1))))
    return rows


# --------------------------------------------------------------------------------------------
# Proposition 2: {v-e}, (30)-(42)

VE_BASIS = ("cos^3", "sin cos^2", "cos^2", "sin cos", "sin", "cos", "1")  # (33): c1 .. c7


def ve_coefficients(contact, theta_c: float, delta: float, mu_unit: float, v0, feats) -> np.ndarray:
    """The coefficients ``c_1 .. c_7`` of (33) of F1p for a {v-e} contact at one delta.

    ``F1p(theta') = c1 cos^3 + c2 sin cos^2 + c3 cos^2 + c4 sin cos + c5 sin + c6 cos + c7`` at
    ``theta = theta_c + theta'``; forms over A, shape (n_features, 7, 6), for friction ``mu_unit``.
    """
    th = np.linspace(-0.6, 0.6, 11)
    f1 = f1p_forms(contact, theta_c + th, np.full_like(th, delta), mu_unit, v0, feats)[0]  # (11, nf, 6)
    c, s = np.cos(th), np.sin(th)
    basis = np.stack([c ** 3, s * c ** 2, c ** 2, s * c, s, c, np.ones_like(c)], -1)
    nf = f1.shape[-2]
    return fit_basis(f1.reshape(len(th), -1), basis).reshape(7, nf, 6).transpose(1, 0, 2)


def prop2_exprs(c: list[Expr], theta_m: float) -> dict[str, Expr]:
    """(36)-(38) (or (39)-(41) at mu_M) from the coefficients ``c1 .. c7`` of (33)-(35).

    ``F0+ = a + a+ sin`` for ``theta' >= 0``: each ``cos^k`` replaced by 1 if its coefficient is
    positive, by ``cos^k theta_M`` if negative (so the term is ``max(c, c cos^k theta_M)``); for
    ``theta' <= 0`` the same for the cos-only terms and the opposite for the terms with ``sin``
    (``min``), giving ``F0- = a + a- sin``. Then ``a < 0`` (36), ``a + a+ sin theta_M < 0`` (37),
    ``a - a- sin theta_M < 0`` (38).
    """
    kap, s = np.cos(theta_m), np.sin(theta_m)
    c1, c2, c3, c4, c5, c6, c7 = c

    def up(x, k):
        return Max((x, Sum((x,), (kap ** k,))))

    def dn(x, k):
        return Min((x, Sum((x,), (kap ** k,))))

    a = Sum((up(c1, 3), up(c3, 2), up(c6, 1), c7))
    a_plus = Sum((up(c2, 2), up(c4, 1), c5))
    a_minus = Sum((dn(c2, 2), dn(c4, 1), c5))
    return {"a": a, "a+a+ sin": Sum((a, a_plus), (1.0, s)), "a-a- sin": Sum((a, a_minus), (1.0, -s))}


def prop2_printed(spec: Spec, state: StateSpec) -> list[PrintedRow]:
    """Proposition 2 as printed: (36)-(38) at mu = 0 and (39)-(41) at mu_M, at the two delta ends.

    Per (sub-)box and feature point: 2 delta ends x 2 frictions x 3 inequalities = 12 (Section VI's
    count); (8) at ``theta' = +-theta_M`` and mu_M (D does not depend on delta for {v-e}).
    """
    contact = spec.contact(state, state.contacts[0])
    v0, feats = np.array(spec.v0), spec.features()
    rows: list[PrintedRow] = []
    eqs = {"0": ("(36)", "(37)", "(38)"), "M": ("(39)", "(40)", "(41)")}
    for tag, (tc, tm), [(dc, dm)] in local_boxes(state):
        for dname, d in (("u=-M", dc - dm), ("u=+M", dc + dm)):
            c0 = ve_coefficients(contact, tc, d, 0.0, v0, feats)
            c1 = ve_coefficients(contact, tc, d, 1.0, v0, feats) - c0
            for k, name in enumerate(spec.feature_points):
                for mu in ("0", "M"):
                    cs = [Lin(z_form(a=c0[k, j], mua=c1[k, j] if mu == "M" else None)) for j in range(7)]
                    for eq, (cfg, e) in zip(eqs[mu], prop2_exprs(cs, tm).items()):
                        rows.append(PrintedRow(f"prop2|{state.name}|{name}|{tag}|{eq} {dname}|mu={mu}", "prop2",
                                               state.name, eq, name, f"{dname} {cfg}", f"mu={mu}", e))
        rows += _cond8_one_point(state, contact, tag, [(tc - tm, "theta'=-M"), (tc + tm, "theta'=+M")],
                                 [(dc, "")], v0, feats)
    return rows


# --------------------------------------------------------------------------------------------
# Proposition 3: {e-v, v-e}, (47)-(57)


def f2p_forms(c1, c2, theta, d1, d2, mu1: float, mu2: float, v0, form: str = "eq13") -> tuple[np.ndarray, np.ndarray]:
    """Forms over ``aa`` of F2p and of ``det(Wn^T A W)`` (8) at numeric frictions.

    ``form="eq13"``: (13) as printed, whose two cross terms use ``M12 = wn1^T A w2`` where eq. (11)
    gives ``M21 = wn2^T A w1`` and vice versa; ``"eq11"``: derived from (11), ``det(M) omega``.
    """
    wn1, wt1, _ = wrenches(c1, theta, d1)
    wn2, wt2, _ = wrenches(c2, theta, d2)
    w1, w2 = wn1 + mu1 * wt1, wn2 + mu2 * wt2
    m11, m12, m21, m22 = lin(wn1, w1), lin(wn1, w2), lin(wn2, w1), lin(wn2, w2)
    det = quad(m11, m22) - quad(m12, m21)
    e3 = np.broadcast_to(np.array([0.0, 0.0, 1.0]), w1.shape)
    aw1, aw2 = lin(e3, w1), lin(e3, w2)
    nv1, nv2 = (wn1 @ v0)[..., None], (wn2 @ v0)[..., None]
    if form == "eq13":
        f2 = (det * v0[2] - nv1 * quad(aw1, m22) + nv1 * quad(aw2, m12)
              + nv2 * quad(aw1, m21) - nv2 * quad(aw2, m11))
    elif form == "eq11":
        f2 = (det * v0[2] - nv1 * quad(aw1, m22) + nv2 * quad(aw1, m12)
              + nv1 * quad(aw2, m21) - nv2 * quad(aw2, m11))
    else:
        raise ValueError(f"f2p form {form!r}: expected one of {F2P_FORMS}")
    return f2, det


def h_coefficients(c1, c2, theta_c, d2c, d1, v0, form: str, sign: float) -> np.ndarray:
    """The ``h_1 .. h_6`` of (54) for ``sign * F2p``, each as its (48) coefficients in ``(theta', u)``.

    ``F2p = h1 mu1^2 + h2 mu1 mu2 + h3 mu2^2 + h4 mu1 + h5 mu2 + h6``, ``h_i = q_2i u^2 + q_1i u +
    q_0i`` and ``q_ji = a cos^2 theta' + b cos theta' sin theta' + c`` (47)-(48). Returns forms over
    ``aa``, shape (6 (h1..h6), 3 (power j of u), 3 (a, b, c), 21).
    """
    th = np.linspace(-0.6, 0.6, 7)
    u = np.linspace(-1.0, 1.0, 5)
    tg, ug = np.meshgrid(th, u, indexing="ij")
    theta, d2 = theta_c + tg, d2c + ug
    d1g = np.full_like(theta, d1)

    def at(m1, m2):
        return sign * f2p_forms(c1, c2, theta, d1g, d2, m1, m2, v0, form)[0]

    f00, f10, fm0, f01, f0m, f11 = at(0, 0), at(1, 0), at(-1, 0), at(0, 1), at(0, -1), at(1, 1)
    h6 = f00
    h4, h1 = 0.5 * (f10 - fm0), 0.5 * (f10 + fm0) - f00
    h5, h3 = 0.5 * (f01 - f0m), 0.5 * (f01 + f0m) - f00
    h2 = f11 - h1 - h3 - h4 - h5 - h6
    c, s = np.cos(tg), np.sin(tg)
    trig = np.stack([c ** 2, c * s, np.ones_like(c)], -1)
    powers = np.stack([ug ** j for j in range(3)], -1)
    basis = (powers[..., :, None] * trig[..., None, :]).reshape(-1, 9)
    out = []
    for h in (h1, h2, h3, h4, h5, h6):
        out.append(fit_basis(h.reshape(-1, h.shape[-1]), basis).reshape(3, 3, -1))
    return np.array(out)


def q_bounds(q: tuple[Expr, Expr, Expr], theta_m: float) -> tuple[Expr, Expr]:
    """``(q_M, q_m)`` of (49)-(50) for ``q = a cos^2 + b cos sin + c`` with the printed p bounds.

    ``p_1^+- = max/min{a cos^2 theta_M, a}``, ``p_2^+- = max/min{0, b sin theta_M, b cos theta_M
    sin theta_M}`` (Section V-A1; valid for ``theta' >= 0`` only: :func:`p_i2_printed`).
    """
    a, b, c = q
    kap, s = np.cos(theta_m), np.sin(theta_m)
    p1 = (Sum((a,), (kap ** 2,)), a)
    p2 = (Lin(np.zeros(K)), Sum((b,), (s,)), Sum((b,), (kap * s,)))
    return Sum((Max(p1), Max(p2), c)), Sum((Min(p1), Min(p2), c))


def h_bounds(h: list[tuple[Expr, Expr, Expr]], theta_m: float, delta_m: float) -> tuple[Expr, Expr]:
    """``(h_M, h_m)``: max and min of the set S of Section V-A3a.

    ``S = {q_2 delta_M^2 +- q_1 delta_M + q_0 : q_j = q_Mj or q_mj}`` (16 elements).
    """
    qb = [q_bounds(q, theta_m) for q in h]  # per power j: (q_Mj, q_mj)
    elems = []
    for sgn, (j2, j1, j0) in product((1, -1), product((0, 1), repeat=3)):
        elems.append(Sum((qb[2][j2], qb[1][j1], qb[0][j0]), (delta_m ** 2, sgn * delta_m, 1.0)))
    return Max(tuple(elems)), Min(tuple(elems))


def _exprs_of(coef: np.ndarray, slot) -> list[tuple[Expr, Expr, Expr]]:
    """Per power j of u, the (a, b, c) of (48) as linear forms in one z slot; coef (3, 3, 21)."""
    return [tuple(Lin(z_form(**{slot: coef[j, t]})) for t in range(3)) for j in range(3)]


def _combine(parts: list[tuple[float, np.ndarray, str]]) -> list[tuple[Expr, Expr, Expr]]:
    """``sum_k w_k coef_k`` in z slots ``slot_k``, per power j and trig part: (a, b, c) triples."""
    out = []
    for j in range(3):
        trip = []
        for t in range(3):
            f = np.zeros(K)
            for w, coef, slot in parts:
                f += w * z_form(**{slot: coef[j, t]})
            trip.append(Lin(f))
        out.append(tuple(trip))
    return out


def prop3_printed(spec: Spec, state: StateSpec, form: str = "eq13") -> tuple[list[PrintedRow], list[str]]:
    """Proposition 3 as printed, per (sub-)box: (19), (53) at the four friction extremes, (57), (8).

    With ``G = -sigma F2p`` (reading P3): at each friction corner ``(mu1, mu2)`` in ``{0, mu_M}^2``
    the coefficients ``q_i`` of (47) in z, their bounds (49)-(50), then (19) ``G(0, 0) < 0`` and
    (53) ``delta_M q_M - (1 - delta_M) |q_m0| < 0`` with ``q_M = max(|q_M2|, |q_M1|)`` (the
    polynomial (52) uses the *upper* bounds of q2, q1 and the *lower* bound of q0). Then the case
    split of (54): the Hessian ``[[2 h1, h2], [h2, 2 h3]]`` is indefinite wherever ``h1 h3 = 0``
    identically; then (57) on each edge L1-L4 of the friction box: ``2 mu_M |h'_M1| - |h'_m2| < 0``
    (``h'_1``, ``h'_2`` the mu^2 and mu coefficients of F2p on the edge, bounded over the box by
    the set S), and an edge whose ``h'_1`` is identically zero carries a linear function (no
    stationary point: nothing to impose). (8): ``det(Wn^T A W) > 0`` at the four corners of the
    box and the three nonzero friction extremes.

    Returns ``(rows, notes)``; raises :class:`PrintedError` where (55) or (56) would be needed.
    """
    kinds = [c.kind for c in state.contacts]
    i_ve, i_ev = kinds.index("v-e"), kinds.index("e-v")
    cve, cev = (spec.contact(state, state.contacts[i]) for i in (i_ve, i_ev))
    d_ve = 0.5 * sum(state.contacts[i_ve].delta)  # F2p does not depend on it (15)
    v0 = np.array(spec.v0)
    sigma = float(state.rotation)
    rows: list[PrintedRow] = []
    notes: list[str] = []
    name = state.name
    for tag, (tc, tm), dboxes in local_boxes(state):
        dc, dm = dboxes[i_ev]
        h = h_coefficients(cve, cev, tc, dc, d_ve, v0, form, -sigma)  # (6, 3, 3, 21)
        h1z, h3z = not np.any(h[0]), not np.any(h[2])
        if not (h1z or h3z):
            raise PrintedError(f"state '{name}': the Hessian of F2p in (mu1, mu2) can be definite here, "
                               "and its conditions (55)/(56) are of degree 4 in A, which the printed "
                               "pipeline does not build")
        never = (f"delta_M = {dm:.4g} >= 1: |q_m0|/(q_M + |q_m0|) < 1 can never exceed it"
                 if dm >= 1.0 else None)
        corners = {"(0,0)": (0, 0), "(M,0)": (1, 0), "(0,M)": (0, 1), "(M,M)": (1, 1)}
        for ftag, (m1, m2) in corners.items():
            # G at (m1 mu_M, m2 mu_M) = h6 + mu (m1 h4 + m2 h5) + mu^2 (m1 h1 + m1 m2 h2 + m2 h3)
            parts = [(1.0, h[5], "aa"), (m1, h[3], "muaa"), (m2, h[4], "muaa"),
                     (m1, h[0], "mu2aa"), (m1 * m2, h[1], "mu2aa"), (m2, h[2], "mu2aa")]
            q = _combine(parts)
            centre = Sum((q[0][0], q[0][2]))  # cos^2 0 = 1, sin 0 = 0
            rows.append(PrintedRow(f"prop3|{name}|-|{tag}|(19) centre|mu={ftag}", "prop3", name, "(19)", "-",
                                   "centre", f"mu={ftag}", centre))
            qb = [q_bounds(x, tm) for x in q]  # per power j of u: (q_Mj, q_mj)
            qmax2, qmax1, qmin0 = qb[2][0], qb[1][0], qb[0][1]
            q_max = Max((Abs(qmax2), Abs(qmax1)))
            e = Sum((q_max, Abs(qmin0)), (dm, -(1.0 - dm)))
            rows.append(PrintedRow(f"prop3|{name}|-|{tag}|(53)|mu={ftag}", "prop3", name, "(53)", "-", "box",
                                   f"mu={ftag}", e, never))
        # (57): the four edges of the friction box
        edges = {"L1 (mu2=0)": (h[0], [(1.0, h[3], "aa")]),
                 "L2 (mu1=0)": (h[2], [(1.0, h[4], "aa")]),
                 "L3 (mu2=M)": (h[0], [(1.0, h[3], "aa"), (1.0, h[1], "muaa")]),
                 "L4 (mu1=M)": (h[2], [(1.0, h[4], "aa"), (1.0, h[1], "muaa")])}
        for ename, (hp1, hp2_parts) in edges.items():
            if not np.any(hp1):
                notes.append(f"{name} {tag} (57) {ename}: h'_1 = 0 identically, F2p is linear along the edge")
                continue
            hp1_max, _ = h_bounds(_exprs_of(hp1, "aa"), tm, dm)
            _, hp2_min = h_bounds(_combine(hp2_parts), tm, dm)
            e = Sum((MulMu(Abs(hp1_max)), Abs(hp2_min)), (2.0, -1.0))
            rows.append(PrintedRow(f"prop3|{name}|-|{tag}|(57) {ename}|mu=M", "prop3", name, "(57)", "-", ename,
                                   "mu=M", e))
        # (8) at the box corners and the nonzero friction extremes
        for (ts, us), (ftag, (m1, m2)) in product(product((-1, 1), repeat=2), list(corners.items())[1:]):
            th, d2 = np.array(tc + ts * tm), np.array(dc + us * dm)
            _, d00 = f2p_forms(cve, cev, th, np.array(d_ve), d2, 0.0, 0.0, v0, form)
            _, d10 = f2p_forms(cve, cev, th, np.array(d_ve), d2, 1.0, 0.0, v0, form)
            _, d01 = f2p_forms(cve, cev, th, np.array(d_ve), d2, 0.0, 1.0, v0, form)
            _, d11 = f2p_forms(cve, cev, th, np.array(d_ve), d2, 1.0, 1.0, v0, form)
            lin_mu = m1 * (d10 - d00) + m2 * (d01 - d00)
            bil = m1 * m2 * (d11 - d10 - d01 + d00)
            cfg = f"theta'={'+' if ts > 0 else '-'}M,u={'+' if us > 0 else '-'}M"
            rows.append(PrintedRow(f"cond8|{name}|-|{tag}|(8) {cfg}|mu={ftag}", "cond8", name, "(8)", "-", cfg,
                                   f"mu={ftag}", Lin(z_form(aa=-d00, muaa=-lin_mu, mu2aa=-bil))))
    return rows, notes


# --------------------------------------------------------------------------------------------
# All states


def printed_rows(spec: Spec, f2p: str = "eq13", rule29: str = "point") -> tuple[list[PrintedRow], list[str]]:
    """Every printed inequality of a spec, in state order, and notes on what holds identically.

    Raises :class:`PrintedError` for a state type the printed pipeline does not build.
    """
    if f2p not in F2P_FORMS:
        raise ValueError(f"f2p {f2p!r}: expected one of {F2P_FORMS}")
    if rule29 not in RULES_29:
        raise ValueError(f"rule29 {rule29!r}: expected one of {RULES_29}")
    rows: list[PrintedRow] = []
    notes: list[str] = []
    for st in spec.states:
        kinds = sorted(c.kind for c in st.contacts)
        if kinds == ["e-v"]:
            rows += prop1_printed(spec, st, rule29)
        elif kinds == ["v-e"]:
            rows += prop2_printed(spec, st)
        elif kinds == ["e-v", "v-e"]:
            r, n = prop3_printed(spec, st, f2p)
            rows += r
            notes += n
        else:
            prop = "Proposition 4" if kinds == ["e-v", "e-v"] else "Proposition 5"
            raise PrintedError(f"state '{st.name}' ({st.type}): {prop} is not built by --conditions printed")
    return rows, notes


def census(rows: list[PrintedRow]) -> dict:
    """The rows counted in the paper's terms: by family, equation, state, feature point, configuration."""
    def count(key) -> dict:
        out: dict = {}
        for r in rows:
            k = key(r)
            out[k] = out.get(k, 0) + 1
        return dict(sorted(out.items()))

    per_state = {}
    for r in rows:
        s = per_state.setdefault(r.state, {"total": 0, "by_equation": {}})
        s["total"] += 1
        s["by_equation"][r.equation] = s["by_equation"].get(r.equation, 0) + 1
    return {"total": len(rows), "by_family": count(lambda r: r.family), "by_equation": count(lambda r: r.equation),
            "by_state": per_state, "by_feature": count(lambda r: f"{r.state}|{r.feature}"),
            "by_configuration": count(lambda r: f"{r.state}|{r.config}"),
            "never_hold": [r.label for r in rows if r.never]}


# --------------------------------------------------------------------------------------------
# The printed formulas on plain numbers (for the tests)


def cond29_lhs(f_corners: np.ndarray) -> float:
    """Left side ``s0 / (sM + s0)`` of (29) from (27)-(28).

    Args:
        f_corners: shape (n_corners, 4): coefficients ``(f0, f1, f2, f3)`` of the cubic in delta
            (22) at each (friction, theta) extreme, for F0 and FM alike.
    """
    f = np.asarray(f_corners, float)
    s_m = float(np.max(np.abs(f[:, 1:])))
    s_0 = float(np.min(np.abs(f[:, 0])))
    return s_0 / (s_m + s_0)


def cond29(f_corners: np.ndarray, delta_m: float) -> bool:
    """Condition (29) as printed: ``s0 / (sM + s0) > delta_M``. Always false when ``delta_M >= 1``."""
    return cond29_lhs(f_corners) > delta_m


def p_i2_printed(b: float, theta_m: float) -> tuple[float, float]:
    """The printed bounds ``(p_i2^-, p_i2^+)`` of ``b cos(theta) sin(theta)`` (Section V-A1).

    ``min/max{0, b sin theta_M, b cos theta_M sin theta_M}``: valid for ``theta in [0, theta_M]``
    only; over ``[-theta_M, theta_M]`` the term reaches ``-|b| cos theta_M sin theta_M``.
    """
    vals = (0.0, b * np.sin(theta_m), b * np.cos(theta_m) * np.sin(theta_m))
    return min(vals), max(vals)


def cond56(mu_s: tuple[float, float], mu_max: tuple[float, float]) -> bool:
    """Condition (56) as printed for a negative definite Hessian: ``mu_si >= mu_Mi`` for both i."""
    return mu_s[0] >= mu_max[0] and mu_s[1] >= mu_max[1]
