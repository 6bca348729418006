"""The control loop of docs/device.md, run as printed on the exported peg scene (needs MuJoCo)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from admsel.cli import main
from problems import PEG, ROOT

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is not installed (pip install 'admsel[mujoco]')")

PENETRATION_TOL = 1e-3  # the deepest the part may sink into the fixture, at any step (length units; 1.9e-4 seen)


def _docs_loop() -> str:
    """The python block of docs/device.md that runs an exported scene (the one with the keyframe reset)."""
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "device.md").read_text(), re.S)
    loops = [b for b in blocks if "mj_resetDataKeyframe" in b]
    assert len(loops) == 1
    return loops[0]


def test_the_docs_loop_stops_seated_from_the_exported_worst_start(tmp_path, monkeypatch):
    """From the default export (the worst corner of the insertion report's initial set), the loop of
    docs/device.md lands on the fixture, slides in and stops seated: the lowest point within the
    cut-off of the bottom, before its step limit, the part never deeper in the fixture (or its
    bottom) than PENETRATION_TOL at any step (MuJoCo's contact distances, read after each mj_step)."""
    xml = tmp_path / "peg.xml"
    assert main(["export", str(PEG), "--mjcf", str(xml), "--A", str(ROOT / "results" / "peg-insertion.json"),
                 "--quiet"]) == 0
    code = _docs_loop()
    assert '"peg.xml"' in code
    deepest, touched, step = [0.0], [0], mujoco.mj_step

    def watched(m, d):  # the loop's mj_step, and the deepest contact after it
        step(m, d)
        if d.ncon:
            deepest[0] = min(deepest[0], float(d.contact.dist[:d.ncon].min()))
            touched[0] += 1

    monkeypatch.setattr(mujoco, "mj_step", watched)
    ns: dict = {}
    exec(compile(code.replace('"peg.xml"', repr(str(xml))), "docs/device.md", "exec"), ns)
    m, d, body, part, th = ns["m"], ns["d"], ns["body"], ns["part"], ns["th"]
    x0 = mujoco.MjModel.from_xml_path(str(xml)).body("part0").pos[0]  # the start (the loop moves the body)
    low = d.xpos[body, 1] + (part @ [np.sin(th), np.cos(th)]).min()
    bottom, cut = m.numeric("bottom").data[0], m.numeric("cut_off").data[0]
    assert ns["step"] < 80000 - 1  # stopped by the seated test, not the step limit
    assert low <= bottom + cut and low >= bottom - PENETRATION_TOL
    assert touched[0] > 1000 and -deepest[0] < PENETRATION_TOL  # it slid along the fixture, barely sinking in
    assert abs(x0) > 0.1 and abs(d.xpos[body, 0]) < 0.06  # it started off the axis and the fixture guided it in


def test_export_start_is_a_corner_of_the_initial_set_or_a_given_pose(tmp_path, capsys):
    """``--start``: the worst corner by default (the largest error measure of the four), ``corner:K``,
    ``centre``, ``X,Y,THETA_DEG``; anything else is one line, exit 2, nothing written."""
    import admsel
    from admsel.geometry import rot
    from admsel.mujoco_engine import initial_corners

    p = admsel.load(PEG)
    ini = admsel.read_report(ROOT / "results" / "peg-insertion.json").initial_set
    corners = initial_corners(p.spec, ini)
    feats = p.spec.features()
    err = [np.max(np.linalg.norm(c[:2] + rot(c[2], feats) - feats, axis=1)) for c in corners]

    def pose(*start):
        xml = tmp_path / "s.xml"
        assert main(["export", str(PEG), "--mjcf", str(xml), "--A", str(ROOT / "results" / "peg-insertion.json"),
                     *start, "--quiet"]) == 0
        m = mujoco.MjModel.from_xml_path(str(xml))
        b = m.body("part0")
        return np.array([b.pos[0], b.pos[1], 2 * np.arctan2(b.quat[3], b.quat[0])])

    np.testing.assert_allclose(pose(), corners[int(np.argmax(err))], rtol=1e-9, atol=1e-12)
    assert max(err) > min(err)  # the corners differ, so "worst" chose one
    for k in range(4):
        np.testing.assert_allclose(pose("--start", f"corner:{k}"), corners[k], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(pose("--start", "centre")[[0, 2]], [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(pose("--start", "0.1,3,2"), [0.1, 3.0, np.radians(2)], rtol=1e-9)
    bad = tmp_path / "bad.xml"
    for start in ("corner:4", "1,2", "best", "1,2,nan"):
        assert main(["export", str(PEG), "--mjcf", str(bad), "--A", str(ROOT / "results" / "peg-insertion.json"),
                     "--start", start]) == 2
        err_line = capsys.readouterr().err
        assert err_line.count("\n") == 1 and "worst, centre, corner:K" in err_line and not bad.exists()
