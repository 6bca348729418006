"""The documentation: the site builds strictly (executing the tutorial), its links resolve, the
generated tables are current, README is a landing page whose links resolve, and the screenshots
are taken where Chromium is installed."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest

from problems import ROOT


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """``mkdocs build --strict`` into a scratch folder; the tutorial is executed on the way."""
    out = tmp_path_factory.mktemp("site")
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    r = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
                       cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    log = r.stdout + r.stderr
    assert r.returncode == 0, log[-4000:]
    assert "WARNING -" not in log and "ERROR -" not in log, log[-4000:]
    return out


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links: list[str] = []
        self.ids: set[str] = set()
        self.images: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        for key in ("href", "src"):
            if a.get(key):
                self.links.append(a[key])
        if tag == "img" and a.get("src"):
            self.images.append(a["src"])


def _pages(site: Path) -> dict[Path, _Page]:
    pages = {}
    for f in site.rglob("*.html"):
        p = _Page()
        p.feed(f.read_text())
        pages[f.resolve()] = p
    return pages


@pytest.mark.slow
def test_every_link_and_image_of_the_site_resolves(site):
    """Relative links and images point at files of the built site, and #anchors at ids on the page.
    (404.html is served from the site root with absolute links; external links are not followed.)"""
    pages = _pages(site)
    bad = []
    for f, page in pages.items():
        if f.name == "404.html":
            continue
        for link in page.links:
            if re.match(r"^[a-z][a-z0-9+.-]*:", link) or link.startswith("//"):
                continue
            path, _, frag = link.partition("#")
            target = (f.parent / path).resolve() if path else f
            if path.endswith("/"):
                target = target / "index.html"
            if not target.exists():
                bad.append(f"{f.name}: {link} (missing)")
            elif frag and target.suffix == ".html" and frag not in pages[target].ids:
                bad.append(f"{f.name}: {link} (no such anchor)")
    assert not bad, "\n".join(bad)
    assert len(pages) >= 15


def test_the_tutorial_is_executed_with_its_figures(site):
    html = (site / "tutorial.html").read_text()
    assert html.count('src="data:image/png;base64,') == 4  # show, the certified set, simulate, sweep
    assert "Traceback" not in html  # (a cell that raises fails the build: allow_errors is false)
    for text in ("10 states from", "optimal mu_M =", "whole insertion", "passed"):
        assert text in html, text


def test_the_cli_reference_is_generated_from_the_parser(site):
    from admsel.cli import build_parser

    html = (site / "cli.html").read_text()
    assert "<!-- cli-reference -->" not in html
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    assert set(sub.choices) >= {"solve", "verify", "bound", "sweep", "enumerate", "simulate", "show", "export"}
    for name, p in sub.choices.items():
        assert f"usage: admsel {name}" in html, name
        for action in p._actions:  # every flag of every command
            for flag in action.option_strings:
                assert flag in html, (name, flag)


def test_the_api_reference_documents_the_public_api(site):
    import admsel

    html = (site / "api.html").read_text()
    for name in admsel.__all__:
        if not name.startswith("__"):
            assert f'id="admsel.{name}"' in html, name
    for method in ("solve", "verify", "bound", "simulate", "sweep", "enumerate", "show"):
        assert f'id="admsel.Problem.{method}"' in html, method
    assert ":func:" not in html and ":class:" not in html  # Sphinx roles rendered as code


def _docs_tables():
    spec = importlib.util.spec_from_file_location("docs_tables", ROOT / "scripts" / "docs_tables.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_the_generated_tables_are_current():
    """Every generated block of README and docs/ equals what scripts/docs_tables.py builds from the
    committed reports (run it after regenerating results/)."""
    dt = _docs_tables()
    cache: dict[str, str] = {}
    stale = [f.name for f in dt.FILES if dt.render(f.read_text(), cache) != f.read_text()]
    assert not stale, f"stale generated tables in {stale}: run python scripts/docs_tables.py"
    assert {"headline", "problems", "simulate-compare", "simulate-insertion"} <= set(cache)


def test_a_stale_table_is_found():
    dt = _docs_tables()
    text = (ROOT / "README.md").read_text()
    tampered = text.replace("| certified mu_M | 0.8314 |", "| certified mu_M | 0.9999 |")
    assert tampered != text
    assert dt.render(tampered, {}) == text


def test_readme_is_a_landing_page():
    text = (ROOT / "README.md").read_text()
    assert len(text.encode()) <= 8 * 1024
    commands = re.findall(r"^make \w+", text.split("```", 3)[1], re.M)
    assert commands == ["make solve", "make test"]  # the two commands come first
    links = re.findall(r"\]\(([^)\s]+)\)", text)
    assert links
    for link in links:
        if re.match(r"^[a-z]+:", link):
            continue
        path, _, frag = link.partition("#")
        target = ROOT / path
        assert target.exists(), link
        if frag:
            slugs = {re.sub(r"[^\w\- ]", "", h).strip().lower().replace(" ", "-")
                     for h in re.findall(r"^#+ (.+)$", target.read_text(), re.M)}
            assert frag in slugs, link


def test_the_screenshots_of_the_site(site, tmp_path):
    """Headless Chromium renders the landing page and the tutorial (skips without Chromium)."""
    spec = importlib.util.spec_from_file_location("screenshots", ROOT / "scripts" / "screenshots.py")
    shots = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(shots)
    if shots.chromium() is None:
        pytest.skip("no Chromium installed (Debian: apt install chromium); screenshots not taken")
    written = shots.take(site, tmp_path, {"index": 1200, "tutorial": 1200})
    for png in written:
        data = png.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        assert (width, height) == (shots.WIDTH, 1200)
        assert len(data) > 20_000  # a rendered page, not a blank one
    for name in ("index", "tutorial"):
        assert (ROOT / "docs" / "screenshots" / f"{name}.png").exists()  # the committed ones
