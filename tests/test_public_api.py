"""The public API: what the CLI, the scripts and the benchmarks stand on."""

from __future__ import annotations

import ast
import json
import subprocess
import sys

import numpy as np
import pytest

import admsel
from problems import REL, ROOT, assert_reports_close

# benchmarks may time single stages through these documented building blocks (docs: Python API)
BUILDING_BLOCKS = {"admsel.conditions", "admsel.nlp", "admsel.solve", "admsel.insertion", "admsel.printed",
                   "admsel.rows", "admsel.guarantee", "admsel.pipeline", "admsel.spatial"}


def _imports(tree):
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "admsel":
            yield node.module, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "admsel":
                    yield a.name, []


def _check_public(name: str, source: str, allowed: set[str]) -> None:
    """No private module (admsel._x) or name (_x); only the ``allowed`` modules; every top-level
    name used (imported or as ``admsel.x``) is in admsel.__all__."""
    tree = ast.parse(source)
    for module, names in _imports(tree):
        assert not any(part.startswith("_") for part in module.split(".")), (name, module)
        assert not any(n.startswith("_") for n in names), (name, module, names)
        assert module in allowed, (name, module)
        if module == "admsel":
            assert set(names) <= set(admsel.__all__), (name, names)
    used = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)
            and n.value.id == "admsel"}
    assert used <= set(admsel.__all__), (name, used - set(admsel.__all__))


@pytest.mark.parametrize("folder", ["scripts", "benchmarks"])
def test_scripts_and_benchmarks_use_public_names_only(folder):
    """Scripts only the top-level API, benchmarks also the building blocks."""
    files = sorted((ROOT / folder).glob("*.py"))
    assert files
    for f in files:
        _check_public(f.name, f.read_text(), {"admsel"} | (BUILDING_BLOCKS if folder == "benchmarks" else set()))


def test_the_tutorial_uses_public_names_only():
    nb = json.loads((ROOT / "docs" / "tutorial.ipynb").read_text())
    code = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    assert "import admsel" in code
    _check_public("docs/tutorial.ipynb", code, {"admsel"})


@pytest.mark.slow
def test_load_parses_and_does_not_enumerate():
    p = admsel.load(ROOT / "problems" / "peg-auto.yaml")
    assert p.auto and p.states == ()
    assert len(p.expanded().states) == 8
    tree = ast.parse((ROOT / "src" / "admsel" / "spec.py").read_text())
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
    assert "admsel.enumerate" not in imported  # parsing a spec cannot run the enumerator


@pytest.mark.slow
def test_the_one_liner_prints_the_committed_optimum():
    out = subprocess.run([sys.executable, "-c", "import admsel; print(admsel.load('problems/peg.yaml').solve().mu_M)"],
                         cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    assert float(out) == pytest.approx(json.loads((ROOT / "results" / "peg.json").read_text())["mu_M"], rel=REL)


@pytest.mark.slow
def test_the_api_report_is_the_cli_report_and_the_committed_one(tmp_path):
    """The same spec through the API and through the CLI gives the same report (timing and versions
    aside), and both equal the committed report to a relative 1e-9 (identical bytes hold only on one
    machine: another CPU moves the last bits)."""
    from admsel.cli import main
    from admsel.files import strip_timing

    r = admsel.load(ROOT / "problems" / "peg.yaml").solve()
    out = tmp_path / "cli.json"
    assert main(["solve", str(ROOT / "problems" / "peg.yaml"), "-o", str(out), "--quiet"]) == 0
    cli = json.loads(out.read_text())
    committed = json.loads((ROOT / "results" / "peg.json").read_text())
    assert_reports_close(strip_timing(cli), strip_timing(r.to_dict()))
    committed["spec_file"] = r["spec_file"]  # the committed report was written from a relative path
    assert_reports_close(strip_timing(r.to_dict()), strip_timing(committed))


def test_errors_are_typed():
    with pytest.raises(admsel.SpecError) as err:
        admsel.load(ROOT / "problems" / "missing.yaml")
    assert "missing.yaml" in str(err.value) and err.value.file.endswith("missing.yaml")
    p = admsel.load(ROOT / "problems" / "peg.yaml")
    with pytest.raises(admsel.UsageError):
        admsel.from_flags("insertion", no_jam=True)  # a combination the API cannot even express
    with pytest.raises(admsel.UsageError):
        p.solve(guarantee="nonsense")
    with pytest.raises(admsel.SpecError):
        p.verify(np.ones((3, 3)), 0.5)  # not positive definite


def test_result_and_report_objects():
    p = admsel.load(ROOT / "problems" / "peg-frictionless.yaml")
    r = p.solve(starts=1)
    assert r.status in ("optimal", "inaccurate") and r.A.shape == (3, 3)
    np.testing.assert_allclose(np.trace(r.A_normalized), 1.0)
    d = r.to_dict()
    d["status"] = "changed"
    assert r.status != "changed"  # to_dict is a copy
    assert "mu_M" in r.summary()
    c = admsel.compliance_center(r.A)
    np.testing.assert_allclose(admsel.rcc(c), r.A_normalized, atol=1e-12)
