"""The wheel: it builds, carries the example specs, and runs from an installed copy (not the source tree)."""

import os
import shutil
import subprocess
import sys
import zipfile

import pytest

import admsel
from admsel.cli import main
from problems import ROOT


def test_every_example_is_shipped_and_loads():
    """The package's examples are the repository's problems/, each a valid spec."""
    names = admsel.example_names()
    assert names == sorted(p.stem for p in (ROOT / "problems").glob("*.yaml"))
    for name in names:
        assert admsel.example_text(name) == (ROOT / "problems" / f"{name}.yaml").read_text()
    with pytest.raises(admsel.UsageError, match="expected one of hexagon, peg"):
        admsel.example_text("nope")


def test_examples_command_copies_without_overwriting(tmp_path, capsys):
    assert main(["examples"]) == 0
    assert "peg\n" in capsys.readouterr().out
    assert main(["examples", "peg", "-o", str(tmp_path)]) == 0
    assert (tmp_path / "peg.yaml").read_text() == (ROOT / "problems" / "peg.yaml").read_text()
    assert main(["examples", "peg", "-o", str(tmp_path)]) == 2  # exists: not overwritten
    assert main(["examples", "peg", "-o", str(tmp_path / "peg.yaml")]) == 2  # a file, not a folder
    assert main(["examples", "nope", "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 3 and "Traceback" not in err


@pytest.mark.slow
def test_the_wheel_installs_and_solves_from_its_own_examples(tmp_path):
    """`pip wheel .` builds; installed into a folder of its own (the dependencies are this environment's) it
    reports its version, lists and copies its examples and solves the copied peg to the reference optimum."""
    src = tmp_path / "src"  # a copy, so that the build writes nothing into the checkout
    shutil.copytree(ROOT, src, symlinks=True, ignore=shutil.ignore_patterns(".venv", ".git", "site", "results",
                                                                            "__pycache__", "*.egg-info", "build"))
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "--no-build-isolation", "-q",
                    "-w", str(wheels)], check=True, capture_output=True)
    (whl,) = wheels.glob("admsel-*.whl")
    names = zipfile.ZipFile(whl).namelist()
    assert "admsel/problems/peg.yaml" in names and "admsel/cli.py" in names
    assert not any(n.startswith(("tests/", "problems/")) for n in names)
    target = tmp_path / "installed"
    subprocess.run([sys.executable, "-m", "pip", "install", str(whl), "--no-deps", "-q", "--target", str(target)],
                   check=True, capture_output=True)
    work = tmp_path / "work"
    work.mkdir()
    env = {**os.environ, "PYTHONPATH": str(target)}  # the installed copy first, before the editable checkout

    def run(*args):
        return subprocess.run([sys.executable, "-m", "admsel.cli", *args], capture_output=True, text=True, cwd=work,
                              env=env)

    where = subprocess.run([sys.executable, "-c", "import admsel; print(admsel.__file__)"], capture_output=True,
                           text=True, env=env, cwd=work).stdout
    assert where.startswith(str(target))
    assert run("--version").stdout.strip() == f"admsel {admsel.__version__}"
    assert run("examples", "peg").returncode == 0
    res = run("solve", "peg.yaml", "--starts", "1", "--quiet")
    assert res.returncode == 0, res.stderr
    rep = admsel.read_report(work / "results" / "peg.json")
    ref = admsel.read_report(ROOT / "results" / "peg.json")
    assert rep.mu_M == pytest.approx(ref.mu_M, rel=1e-6)
