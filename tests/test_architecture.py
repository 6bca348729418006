"""The package's shape: no import circle, a CLI on the package face only, one seam for guarantees."""

from __future__ import annotations

import ast
import dataclasses
import inspect
import json

import numpy as np
import pytest
import yaml

import admsel
from admsel import cli
from problems import PEG, ROOT

SRC = ROOT / "src" / "admsel"


def _module_name(path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _import_graph() -> dict[str, set[str]]:
    """Every admsel module -> the admsel modules it imports, at any depth of the file (function-level too)."""
    files = sorted(SRC.rglob("*.py"))
    modules = {_module_name(f) for f in files}
    graph: dict[str, set[str]] = {}
    for f in files:
        me = _module_name(f)
        out = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "admsel":
                if node.module == "admsel":  # from admsel import x: a submodule, or the package face
                    for a in node.names:
                        out.add(f"admsel.{a.name}" if f"admsel.{a.name}" in modules else "admsel")
                else:
                    out.add(node.module)
            elif isinstance(node, ast.Import):
                out |= {a.name for a in node.names if a.name.split(".")[0] == "admsel"}
        graph[me] = {m for m in out if m in modules and m != me}
    return graph


def test_no_import_circle_even_through_function_level_imports():
    graph = _import_graph()
    state: dict[str, int] = {}

    def visit(m, stack):
        state[m] = 1
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                raise AssertionError("import circle: " + " -> ".join(stack[stack.index(n):] + [n]))
            if not state.get(n):
                visit(n, stack + [n])
        state[m] = 2

    for m in sorted(graph):
        if not state.get(m):
            visit(m, [m])


def test_no_module_imports_the_package_face():
    """Only the CLI (the layer above the API) and the face itself use ``import admsel``."""
    graph = _import_graph()
    users = sorted(m for m, deps in graph.items() if "admsel" in deps and m not in ("admsel", "admsel.cli"))
    assert users == []


def test_the_leaves_import_nothing_from_admsel():
    graph = _import_graph()
    for leaf in ("admsel.files", "admsel.errors", "admsel.version"):
        assert graph[leaf] == set(), (leaf, graph[leaf])


def test_the_cli_stands_on_the_package_face_only():
    tree = ast.parse((SRC / "cli.py").read_text())
    froms = [n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module
             and n.module.startswith("admsel")]
    imports = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
               if a.name.startswith("admsel")]
    assert froms == [] and imports == ["admsel"]
    used = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)
            and n.value.id == "admsel"}
    assert used <= set(admsel.__all__), used - set(admsel.__all__)


def test_no_private_name_crosses_a_module():
    for f in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("admsel"):
                private = [a.name for a in node.names if a.name.startswith("_") and a.name != "__version__"]
                assert not private, (f.name, node.module, private)


def test_solve_takes_at_most_eight_parameters():
    p = admsel.load(PEG)
    assert len(inspect.signature(p.solve).parameters) <= 8


def test_a_guarantee_is_a_frozen_option_object():
    g = admsel.Instant(no_jam=True)
    assert g.model == "rigid" and admsel.Instant().model == "sliding" and admsel.Insertion().model == "rigid"
    with pytest.raises(dataclasses.FrozenInstanceError):
        g.no_jam = False
    assert admsel.Insertion(3.0) == admsel.Insertion(tilt_max=3.0)
    with pytest.raises(admsel.UsageError):
        admsel.Insertion(tilt_max=95)
    with pytest.raises(admsel.UsageError):
        admsel.Printed(f2p="eq12")


@pytest.mark.parametrize("flags, message", [
    (dict(guarantee="insertion", no_jam=True), "--no-jam"),
    (dict(tilt_max=3.0), "--tilt-max: only with --guarantee insertion"),
    (dict(f2p="eq11"), "--printed-f2p: only with --conditions printed"),
    (dict(conditions="printed", solver="sqp"), "--solver sqp: not with --conditions printed"),
    (dict(conditions="printed", guarantee="insertion"), "--guarantee insertion: not with --conditions printed"),
])
def test_impossible_flag_combinations_are_refused_in_one_place(flags, message):
    with pytest.raises(admsel.UsageError, match=message.replace("-", r"\-")):
        admsel.from_flags(**flags)


def test_printed_solver_refused_before_any_work():
    with pytest.raises(admsel.UsageError, match="sqp"):
        admsel.load(PEG).solve(guarantee=admsel.Printed(), solver="sqp")


def test_simulate_with_mujoco_missing_exits_2_with_the_install_hint(monkeypatch, capsys, tmp_path):
    from admsel import mujoco_engine

    def missing():
        raise mujoco_engine.MujocoUnavailable("MuJoCo is not installed (pip install 'admsel[mujoco]')")

    monkeypatch.setattr(mujoco_engine, "mujoco_module", missing)
    a = tmp_path / "a.json"
    a.write_text(json.dumps({"A": np.eye(3).tolist()}))
    out = tmp_path / "sim.json"
    code = cli.main(["simulate", str(PEG), "--A", str(a), "--mu", "0.3", "--engine", "mujoco", "--trials", "2",
                     "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "pip install 'admsel[mujoco]'" in err
    assert "internal error" not in err and not out.exists()


@pytest.mark.slow
def test_simulation_reports_carry_their_header():
    p = admsel.load(PEG)
    sim = p.simulate(np.eye(3) / 3, 0.2, trials=2, seed=1)
    d = sim.to_dict()
    assert d["schema"] == "admsel.simulate/1" and d["name"] == "peg" and d["spec_sha256"] == p.spec.sha256
    assert np.allclose(d["A"], np.eye(3) / 3)


def test_read_report_refuses_what_is_not_a_report(tmp_path):
    for text in ("{}", "[1]", "not json"):
        f = tmp_path / "r.json"
        f.write_text(text)
        with pytest.raises(admsel.SpecError):
            admsel.read_report(f)
    with pytest.raises(admsel.SpecError):
        admsel.read_report(tmp_path / "missing.json")


@pytest.mark.slow
def test_a_sweep_of_a_document_keeps_its_overrides(tmp_path):
    """``from_document(doc).sweep`` solves the document itself (it used to re-read a file named
    ``<document>``), and ``with_options`` overrides reach every point (they used to be dropped)."""
    doc = yaml.safe_load(PEG.read_text())
    p = admsel.from_document(doc).with_options(mu_max=0.5)
    assert p.spec.options.mu_max == 0.5
    sw = p.sweep([5.0], output=tmp_path / "s.json", starts=2, exact_grid=(5, 5, 3))
    (pt,) = sw.points
    assert sw["overrides"] == {"mu_max": "0.5"}
    assert pt["status"] == "optimal" and pt["mu_M"] == pytest.approx(0.5, rel=1e-9)
    assert "mu_M = mu_max" in pt["active_bounds"]
    # a second override keeps the first
    q = p.with_options(margin=1e-5)
    assert q.spec.options.mu_max == 0.5 and q.spec.options.margin == 1e-5


def test_printed_flags_at_their_defaults_are_not_a_misuse():
    """``--printed-repair none`` without ``--conditions printed`` names the default: accepted, as before."""
    assert admsel.from_flags(f2p="eq13", rule29="point", repair="none") == admsel.Instant()
    assert admsel.from_flags(conditions="printed", repair="sub-boxes") == admsel.Printed(repair="sub-boxes")


def test_verify_takes_theta_from_the_report_unless_told(tmp_path):
    from admsel.api import target_guarantee

    rep = tmp_path / "r.json"
    rep.write_text(json.dumps({"schema": "admsel.report/1", "guarantee": "insertion",
                               "insertion": {"tilt_max_deg": 6.25}}))
    # a report from before the tube has no insertion.funnel: its funnel is the measure
    assert target_guarantee(rep) == admsel.Insertion(6.25, "measure")
    assert target_guarantee(rep, "insertion") == admsel.Insertion(6.25, "measure")  # naming it keeps Theta
    assert target_guarantee(rep, None, 7.0) == admsel.Insertion(7.0, "measure")
    tube = tmp_path / "t.json"
    tube.write_text(json.dumps({"schema": "admsel.report/1", "guarantee": "insertion",
                                "insertion": {"tilt_max_deg": 7.0, "funnel": "tube"},
                                "certified_set": {"tube": {"knots": [{"depth": 0.0, "theta_deg": 5.0},
                                                                     {"depth": 2.0, "theta_deg": 6.0}]}}}))
    assert target_guarantee(tube) == admsel.Insertion(7.0, "tube", ((0.0, 5.0), (2.0, 6.0)))
    assert target_guarantee(rep, "instant") == admsel.Instant()
    assert target_guarantee(PEG) == admsel.Instant() and target_guarantee(PEG, "insertion") == admsel.Insertion()
    with pytest.raises(admsel.UsageError):
        target_guarantee(rep, None, 95.0)


def test_the_bound_report_prints_its_summary_not_its_json():
    """``admsel bound`` printed the report as JSON: its summary was set on the instance, not the class."""
    rep = admsel.Bound({"name": "peg", "policy": "rigid", "grid": 3, "rows": 10, "no_jam_samples": 2,
                        "status": "optimal", "mu_bound": 1.5, "mu_bound_sliding": 1.9, "note": "n"})
    text = rep.summary("out.json")
    assert text.startswith("admsel bound  peg") and "mu_bound   1.500000 (optimal)" in text
    assert text.endswith("report     out.json") and rep.mu_bound == 1.5
