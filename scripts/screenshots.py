"""Screenshots of the built documentation site in headless Chromium (Debian's ``chromium``).

    .venv/bin/mkdocs build                      # the site, into site/
    .venv/bin/python scripts/screenshots.py     # docs/screenshots/*.png from site/

Each page is opened from disk (the site uses plain file URLs and no web fonts, so it reads
offline) at 1280 pixels wide and a fixed height, and saved as a PNG. ``--site`` and ``--out``
choose other folders; tests/test_docs.py runs the same function into a scratch folder.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# page -> window height in pixels (the part worth looking at: the landing page's table and
# picture; the tutorial's first figures)
PAGES = {"index": 2600, "tutorial": 4200, "api": 1600, "cli": 1600}
WIDTH = 1280


def chromium() -> str | None:
    """The Chromium executable, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def screenshot(browser: str, page: Path, png: Path, height: int) -> None:
    """One page of the built site to a PNG (raises if Chromium fails or writes nothing)."""
    with tempfile.TemporaryDirectory() as profile:
        cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               f"--user-data-dir={profile}", f"--window-size={WIDTH},{height}", "--virtual-time-budget=5000",
               f"--screenshot={png}", page.resolve().as_uri()]
        subprocess.run(cmd, check=True, capture_output=True, timeout=120)
    if not png.exists() or png.stat().st_size == 0:
        raise RuntimeError(f"chromium wrote no screenshot of {page}")


def take(site: Path, out: Path, pages: dict[str, int] = PAGES) -> list[Path]:
    """Screenshots of ``pages`` of the built site in ``out``; returns their paths."""
    browser = chromium()
    if browser is None:
        raise RuntimeError("no Chromium found (Debian: apt install chromium)")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, height in pages.items():
        png = out / f"{name}.png"
        screenshot(browser, site / f"{name}.html", png, height)
        written.append(png)
    return written


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--site", type=Path, default=ROOT / "site")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "screenshots")
    args = ap.parse_args()
    if not (args.site / "index.html").exists():
        print(f"screenshots: {args.site}/index.html: no built site (run .venv/bin/mkdocs build)", file=sys.stderr)
        return 2
    for png in take(args.site, args.out):
        print(png.relative_to(ROOT) if png.is_relative_to(ROOT) else png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
