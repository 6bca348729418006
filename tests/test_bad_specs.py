"""The bad-spec corpus: each file gives exactly its expected one-line error, exit 2, nothing written."""

import subprocess
import sys
from pathlib import Path

import pytest

from admsel.cli import main
from admsel.spec import SpecError, load_spec

CORPUS = sorted((Path(__file__).parent / "bad_specs").glob("*.yaml"))


def test_corpus_size():
    assert len(CORPUS) >= 30
    assert all(p.with_suffix(".err").exists() for p in CORPUS)


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_loader_message(path):
    expected = path.with_suffix(".err").read_text().strip().replace("FILE", str(path))
    with pytest.raises(SpecError) as err:
        load_spec(path)
    assert str(err.value) == expected
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_cli_exit_2_and_nothing_written(path, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "given.json"
    assert main(["solve", str(path)]) == 2
    assert main(["solve", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "Traceback" not in err
    assert not out.exists() and not (tmp_path / "results").exists()


@pytest.mark.parametrize("name", ["00_not_yaml", "28_python_tag", "29_alias_bomb"])
def test_real_entry_point(name, tmp_path):
    path = Path(__file__).parent / "bad_specs" / f"{name}.yaml"
    res = subprocess.run([sys.executable, "-m", "admsel.cli", "solve", str(path)], capture_output=True,
                         text=True, cwd=tmp_path)
    assert res.returncode == 2 and res.stdout == ""
    assert res.stderr.count("\n") == 1 and "Traceback" not in res.stderr
    assert not (tmp_path / "results").exists()
