"""A clone of the repository stands alone: no tracked file reads or cites a path outside it.

A user's clone has nothing beside it, so every file the library, the book and the tests
read must be tracked, and no document may send a reader to a file that is not there.
Three checks over every tracked text file:

* a relative path that climbs out of the repository (``../elsewhere/...`` from the root, or
  ``../../x`` from ``book/``), resolved from the file's own folder and from the root;
* an absolute path of a build or development machine (``/work/``, ``/root/``, ``/home/``);
* a Markdown document named in capitals (``CONTRIBUTING.md``, ``BOOK_STYLE.md``) that the
  repository does not hold.
"""

from __future__ import annotations

import functools
import json
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: ``../`` steps followed by a path: the candidates for a path out of the repository.
RELATIVE = re.compile(r"(?<![\w.])((?:\.\./)+)([\w.-]+(?:/[\w.-]+)*)")
#: Absolute paths of the machines this project is developed and built on.
MACHINE = re.compile(r"(?<![\w.])/(?:work|root|home|Users|tmp/bash_jobs)/[\w.-]")
#: A capitalised Markdown document, as projects name their top-level guides.
GUIDE = re.compile(r"(?<![\w/.-])([A-Z][A-Z_]+\.md)\b")
#: Files whose text is not prose or code (binary data, lock-like pins).
SKIP_SUFFIXES = {".png", ".jpg", ".svg", ".npz", ".rrd", ".zip", ".wasm"}


@functools.lru_cache(maxsize=1)
def tracked_files() -> tuple[Path, ...]:
    """Every file git tracks in this checkout (the repository as a clone receives it)."""
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
    return tuple(ROOT / name for name in out.stdout.decode().split("\0") if name)


def text_of(path: Path) -> str | None:
    """The file's text (a notebook's cell sources and outputs joined), or None if binary."""
    if path.suffix in SKIP_SUFFIXES:
        return None
    try:
        text = path.read_text(encoding="utf-8")
    except (UnicodeDecodeError, FileNotFoundError):
        return None
    if path.suffix == ".ipynb":
        nb = json.loads(text)
        parts = []
        for cell in nb["cells"]:
            parts.append("".join(cell["source"]))
            for out in cell.get("outputs", []):
                parts.append(json.dumps(out))
        return "\n".join(parts)
    return text


def outside_references(path: Path, text: str) -> list[str]:
    """The paths ``text`` (of the tracked file ``path``) names outside the repository."""
    found = []
    for match in RELATIVE.finditer(text):
        climbs, rest = match.group(1), match.group(2)
        inside = False
        for base in (path.parent, ROOT):
            target = (base / climbs / rest).resolve()
            if target == ROOT or ROOT in target.parents:
                inside = True
        if not inside:
            found.append(climbs + rest)
    found += [m.group(0) for m in MACHINE.finditer(text)]
    names = {p.name for p in tracked_files()}
    found += [m.group(1) for m in GUIDE.finditer(text) if m.group(1) not in names]
    return found


def test_the_checks_see_what_they_are_for():
    """The three checks flag what a clone lacks and pass what it holds."""
    here = ROOT / "book" / "page.md"
    assert outside_references(here, 'out_dir = "../build"') == []  # book/ -> the root's build/
    assert outside_references(ROOT / "README.md", "see book/conventions.md") == []
    assert outside_references(ROOT / "README.md", "read ../elsewhere/paper/x.json") == [
        "../elsewhere/paper/x.json"]
    assert outside_references(here, "../../x.txt") == ["../../x.txt"]
    assert outside_references(here, "run /work/main/dev.py") == ["/work/m"]
    assert outside_references(here, "(BOOK_STYLE.md, Light pages)") == ["BOOK_STYLE.md"]
    assert outside_references(here, "the README.md and RENAMES.md") == []


@pytest.mark.parametrize("path", tracked_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_tracked_file_names_a_path_outside_the_repository(path):
    text = text_of(path)
    if path == Path(__file__).resolve():
        pytest.skip("this file's own examples of what the check flags")
    if text is None:
        pytest.skip("not a text file")
    found = outside_references(path, text)
    assert not found, (f"{path.relative_to(ROOT)} names {found}: a clone has nothing beside it; "
                       "copy what is needed into the repository and name it there")


def test_the_published_readings_are_project_data_with_their_provenance():
    """The audit's default readings are tracked data, each entry saying where it comes from."""
    from geogait import audit

    assert audit.PUBLISHED_PATH.resolve().parent == ROOT / "data"
    assert "data/published_values.json" in {
        str(p.relative_to(ROOT)) for p in tracked_files()}
    entries = audit.load_published()
    assert entries
    for e in entries:
        for key in audit.PROVENANCE_KEYS:
            assert isinstance(e.get(key), str) and e[key].strip(), (e["id"], key)
        assert re.fullmatch(r"Fig\. \d+[a-g]?", e["paper_figure"]), e["paper_figure"]
