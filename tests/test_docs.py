"""The built documentation site (``make docs``) in headless Chromium, with no network.

A formula page renders its math (MathJax output elements, no error boxes), the API page lists
every public function and class, the gallery shows every figure ``make figures`` wrote, and
no page loads anything from outside the site. Needs docs/_build/html and chromium (Debian's
package; .ci/run builds the site and installs chromium first). Outside CI the test is skipped
when either is missing; in CI (CI=true) that is a failure. Screenshots of three pages go to
$GRANMIX_DOCS_SCREENSHOTS when set, else to a temporary directory.
"""

from __future__ import annotations

import importlib
import inspect
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import ROOT

import granmix_sym

SITE = ROOT / "docs" / "_build" / "html"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
IN_CI = os.environ.get("CI", "").lower() in {"1", "true", "yes"}

API_MODULES = ("granmix_sym.mixture", "granmix_sym.hcs", "granmix_sym.transport",
               "granmix_sym.units", "granmix_sym.dsmc", "granmix_sym.scenes", "granmix_sym.chi",
               "granmix_sym.integrals", "granmix_sym.kernels", "granmix_sym.parallel",
               "granmix_sym.config", "granmix_sym.clib", "granmix_sym.pairs",
               "granmix_sym.assembly", "granmix_sym.linalg", "granmix_sym.specialised",
               "granmix_sym.symbolic.store")


def _require_site() -> None:
    missing = [what for what, ok in (("docs/_build/html (make docs)", (SITE / "index.html")
                                      .is_file()), ("chromium", CHROMIUM)) if not ok]
    if missing and IN_CI:
        pytest.fail(f"missing in CI: {', '.join(missing)}")
    if missing:
        pytest.skip(f"missing: {', '.join(missing)}")


def _chromium(page: str, tmp_path: Path, *extra: str) -> subprocess.CompletedProcess:
    """Run headless Chromium on a page of the site, all network routed to a closed port."""
    profile = tmp_path / f"profile-{len(list(tmp_path.iterdir()))}"
    command = [
        CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
        "--disable-background-networking", "--no-first-run", f"--user-data-dir={profile}",
        "--proxy-server=127.0.0.1:9", "--host-resolver-rules=MAP * ~NOTFOUND",
        "--virtual-time-budget=20000", "--window-size=1400,1800", "--hide-scrollbars",
        *extra, (SITE / page).as_uri(),
    ]
    return subprocess.run(command, capture_output=True, text=True, timeout=120, check=True)


def dom(page: str, tmp_path: Path) -> str:
    """The page's DOM after its scripts ran (MathJax typesets on load)."""
    return _chromium(page, tmp_path, "--dump-dom").stdout


def assert_typeset(html: str) -> None:
    """MathJax typeset every formula of the page: no error box (merror), no undefined macro
    (MathJax prints those in red), no TeX source left untypeset."""
    assert "<mjx-container" in html
    assert "<mjx-merror" not in html and "data-mjx-error" not in html
    assert 'mathcolor="red"' not in html
    untypeset = re.sub(r"<mjx-container.*?</mjx-container>", "", html, flags=re.S)
    untypeset = re.sub(r"<(script|style)\b.*?</\1>", "", untypeset, flags=re.S)
    for delimiter in (r"\begin{", r"\[", r"\("):
        assert delimiter not in untypeset, delimiter


@pytest.fixture(scope="module")
def site():
    _require_site()
    return SITE


@pytest.mark.parametrize("kernel", ["zeta0", "Lambda"])
def test_formula_page_renders_its_math(site, tmp_path, kernel):
    html = dom(f"formulas/{kernel}.html", tmp_path)
    manifest = json.loads((ROOT / "generated" / "MANIFEST.json").read_text())
    rendered = len(re.findall(r"<mjx-container[^>]*display=\"true\"", html))
    assert rendered >= len(manifest["kernels"][kernel]["outputs"])
    assert_typeset(html)


@pytest.mark.parametrize("page", ["gallery/index.html", "units.html", "tutorials/errata.html"])
def test_math_of_other_pages_renders(site, tmp_path, page):
    assert_typeset(dom(page, tmp_path))


def test_pages_load_nothing_from_outside_the_site(site):
    for page in ("index.html", "formulas/zeta0.html", "api.html", "gallery/index.html"):
        html = (site / page).read_text()
        sources = re.findall(r"<(?:script|link|img)[^>]+(?:src|href)=\"([^\"]+)\"", html)
        external = [s for s in sources if re.match(r"(https?:)?//", s)]
        assert not external, (page, external)
    assert (site / "_static" / "mathjax" / "tex-chtml.js").is_file()


def public_callables() -> list[str]:
    """module.name of every public function and class of the API modules: their __all__,
    else the functions and classes defined in the module not starting with "_"."""
    names = []
    for module_name in API_MODULES:
        module = importlib.import_module(module_name)
        exported = getattr(module, "__all__", None) or [
            name for name, obj in vars(module).items()
            if not name.startswith("_") and getattr(obj, "__module__", None) == module_name
        ]
        names += [f"{module_name}.{n}" for n in exported
                  if inspect.isfunction(getattr(module, n)) or inspect.isclass(getattr(module, n))]
    return names


def test_api_page_lists_every_public_function(site, tmp_path):
    html = dom("api.html", tmp_path)
    ids = set(re.findall(r'id="(granmix_sym\.[\w.]+)"', html))
    expected = public_callables()
    assert len(expected) > 30
    missing = [name for name in expected if name not in ids]
    assert not missing
    for name in granmix_sym.__all__:   # the top-level names are documented where they live
        assert any(i.endswith(f".{name}") for i in ids), name


def test_gallery_shows_every_figure(site, tmp_path):
    html = dom("gallery/index.html", tmp_path)
    images = sorted(p.name for p in (ROOT / "figures").glob("*.png"))
    assert images, "figures/ has no image: run make figures"
    shown = re.findall(r'<img[^>]+src="([^"]+)"', html)
    for name in images:
        src = [s for s in shown if Path(s).name == name]
        assert src, name
        assert (site / "gallery" / src[0]).resolve().is_file(), src[0]


def test_screenshots_of_three_pages(site, tmp_path):
    folder = Path(os.environ.get("GRANMIX_DOCS_SCREENSHOTS", tmp_path / "screenshots"))
    folder.mkdir(parents=True, exist_ok=True)
    for page, name in (("formulas/Lambda.html", "formula_Lambda.png"), ("api.html", "api.png"),
                       ("gallery/index.html", "gallery.png")):
        _chromium(page, tmp_path, f"--screenshot={folder / name}")
        assert (folder / name).read_bytes().startswith(b"\x89PNG"), name


def test_committed_captions_are_the_reviews():
    """docs/review_captions.json (the gallery's captions, so that the site builds without the
    review) equals what granmix_pages.extract_captions reads from the review, where it lies
    beside the repository (in CI, shared/ next to the clone)."""
    import sys

    sys.path.insert(0, str(ROOT / "docs" / "_ext"))
    import granmix_pages

    committed = json.loads((ROOT / "docs" / "review_captions.json").read_text(encoding="utf-8"))
    assert {"fig1", "fig2", "fig3", "fig4"} <= set(committed)
    assert all(text.strip() for text in committed.values())
    paper = next((p for p in granmix_pages.PAPER_CANDIDATES if p.is_file()), None)
    if paper is None:
        pytest.skip("the review is not beside the repository (shared/paper/)")
    assert granmix_pages.extract_captions(paper) == committed
