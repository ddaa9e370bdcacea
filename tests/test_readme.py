"""The docs' layout sections list what the repository holds, and their links resolve.

README.md's Layout section names every top-level entry and nothing that is gone;
CONTRIBUTING.md's Layout section names every library module and nothing that is gone.
"""

from __future__ import annotations

import re
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
#: The repository's own documents (Markdown) a reader opens outside the book.
DOCS = ["README.md", "CONTRIBUTING.md", "RENAMES.md", "benchmarks/README.md"]
#: Top-level files every Python repository has, which the README's layout may leave out.
UNLISTED = {"build", "README.md", "pyproject.toml", "requirements.txt"}


def layout_block(doc: str) -> str:
    """The first fenced block under ``## Layout`` of ``doc``."""
    text = (REPO_ROOT / doc).read_text(encoding="utf-8")
    section = text.split("\n## Layout", 1)[1]
    return re.search(r"```\n(.*?)```", section, re.S).group(1)


def test_readme_layout_names_every_top_level_entry():
    block = layout_block("README.md")
    tracked = {p.name for p in REPO_ROOT.iterdir()
               if not p.name.startswith(".") and p.name not in UNLISTED
               and not p.name.endswith(".egg-info")}
    missing = sorted(n for n in tracked
                     if not re.search(rf"^{re.escape(n)}(/|\s)", block, re.M))
    assert not missing, f"README.md's Layout section does not mention {missing}"


def test_readme_layout_lists_nothing_that_is_gone():
    block = layout_block("README.md")
    entries = re.findall(r"^([^\s/]+)/?\s", block, re.M)
    assert len(entries) >= 5, f"README.md's Layout section lists too little: {entries}"
    gone = sorted(e for e in entries if not (REPO_ROOT / e).exists())
    assert not gone, f"README.md's Layout section lists entries that do not exist: {gone}"
    described = re.findall(r"\b([\w.]+\.(?:json|py))\b", block)
    absent = sorted(f for f in described
                    if not (REPO_ROOT / f).exists() and not list(REPO_ROOT.glob(f"*/{f}")))
    assert not absent, f"README.md's Layout section names files that do not exist: {absent}"


def test_contributing_layout_names_every_library_module():
    block = layout_block("CONTRIBUTING.md")
    listed = set(re.findall(r"\b(\w+\.py)\b", block))
    package = REPO_ROOT / "geogait"
    modules = {p.name for p in package.rglob("*.py")} - {"__init__.py", "__main__.py"}
    missing = sorted(modules - listed)
    assert not missing, f"CONTRIBUTING.md's Layout section does not describe {missing}"
    folders = sorted({p.parent.name + "/" for p in package.rglob("*.py")} - {"geogait/"})
    unlisted = [f for f in folders if f not in block]
    assert not unlisted, f"CONTRIBUTING.md's Layout section does not name {unlisted}"
    gone = sorted(m for m in listed - modules - {"__init__.py"}
                  if not any((d / m).exists() for d in (REPO_ROOT, REPO_ROOT / "tools")))
    assert not gone, f"CONTRIBUTING.md's Layout section lists modules that do not exist: {gone}"


def test_docs_links_resolve_inside_the_repository():
    """Every relative link and image of the docs points to a file of the repository."""
    for doc in DOCS:
        path = REPO_ROOT / doc
        text = path.read_text(encoding="utf-8")
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            if re.match(r"[a-z]+://", target) or target.startswith("#"):
                continue
            resolved = (path.parent / target.split("#")[0]).resolve()
            assert resolved.is_relative_to(REPO_ROOT), f"{doc} links outside: {target}"
            assert resolved.exists(), f"{doc} links to a missing file: {target}"


def test_readme_figure_is_small():
    images = re.findall(r"!\[[^]]*\]\(([^)]+)\)", (REPO_ROOT / "README.md").read_text())
    assert images, "README.md shows no figure"
    for image in images:
        size = (REPO_ROOT / image).stat().st_size
        assert size < 100_000, f"README.md's figure {image} is {size} bytes (< 100 kB)"
