"""Fuzzing the loader: the only outcomes are a valid spec or a SpecError."""

import copy
import os
import math

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from admsel.spec import Spec, SpecError, parse_spec
from problems import peg_doc

BASE = peg_doc()
EXAMPLES = int(os.environ.get("ADMSEL_FUZZ_EXAMPLES", "300"))

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.text(max_size=8),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from(["theta_max", "-theta_max", "cw", "ccw", "B1", "LC", "v-e", "e-v,v-e"]))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.text(max_size=6), inner, max_size=4)),
                      max_leaves=12)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


ALL_PATHS = list(_paths(BASE))[1:]


def _parent(doc, path):
    node = doc
    for k in path[:-1]:
        node = node[k]
    return node


@st.composite
def mutated(draw):
    doc = copy.deepcopy(BASE)
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(ALL_PATHS))
        try:
            parent = _parent(doc, path)
            key = path[-1]
            node = parent[key]
        except (KeyError, IndexError, TypeError):
            continue
        op = draw(st.sampled_from(["drop", "dup", "retype", "perturb"]))
        if op == "drop":
            del parent[key]
        elif op == "dup" and isinstance(parent, list):
            parent.insert(key, copy.deepcopy(node))
        elif op == "perturb" and isinstance(node, (int, float)) and not isinstance(node, bool):
            parent[key] = node * draw(st.floats(-3, 3)) + draw(st.floats(-1, 1))
        else:
            parent[key] = draw(values)
    return doc


def _check(doc):
    try:
        spec = parse_spec(doc, "<fuzz>")
    except SpecError as err:
        assert "\n" not in str(err)
        return
    assert isinstance(spec, Spec)
    assert all(math.isfinite(x) for x in spec.v0)


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_peg(doc):
    _check(doc)


@settings(max_examples=EXAMPLES, deadline=None)
@given(values)
def test_random_documents(doc):
    _check(doc)


@settings(max_examples=EXAMPLES, deadline=None)
@given(text=st.text(max_size=200))
def test_random_text(text, tmp_path_factory):
    from admsel.spec import load_spec

    p = tmp_path_factory.mktemp("fz") / "s.yaml"
    p.write_text(text, encoding="utf-8")
    try:
        load_spec(p)
    except SpecError as err:
        assert "\n" not in str(err)


def test_base_document_is_valid():
    assert isinstance(parse_spec(copy.deepcopy(BASE), "<base>"), Spec)
    assert yaml.safe_dump(BASE)
