"""Tests of geogait.book: a chapter's numbers file and recorder, and the reproduction audit's tables."""

from __future__ import annotations

import json

import numpy as np
import pytest

import geogait as gg
from geogait import audit
from geogait.book import audit_tables, chapter


@pytest.fixture(scope="module")
def published():
    return audit.load_published()


@pytest.fixture(scope="module")
def rows():
    return audit.audit_entries()


# --------------------------------------------------------------------------- numbers files
@pytest.mark.parametrize("smoke", [True, False])
def test_numbers_file_records_the_mode_and_the_version(tmp_path, smoke):
    path = chapter.write_numbers(tmp_path, "00_x", {"z": np.array([1.0, np.inf])},
                                   smoke=smoke)
    doc = json.loads(path.read_text())
    assert doc["smoke"] is smoke and doc["chapter"] == "00_x"
    assert doc["geogait_version"] == gg.__version__ and doc["numbers"]["z"] == [1.0, "inf"]


def test_numbers_file_needs_the_mode(tmp_path):
    with pytest.raises(TypeError):
        chapter.write_numbers(tmp_path, "00_x", {})  # smoke is required
    with pytest.raises(gg.ShapeInputError, match="smoke"):
        chapter.write_numbers(tmp_path, "00_x", {}, smoke="yes")
    assert not (tmp_path / "numbers" / "00_x.json").exists()


def test_chapter_writes_what_write_numbers_writes(tmp_path):
    """``Chapter.write`` is ``write_numbers`` of the recorded numbers plus ``figures``."""
    ch = chapter.Chapter(tmp_path / "a", "07_demo", smoke=False, glue=False)
    ch.record("x", np.float64(0.5))
    ch.record(y=[1, 2], z={"k": np.inf})
    ch.put("w", 3)
    ch.write({"v": "text"})
    direct = chapter.write_numbers(tmp_path / "b", "07_demo", {
        "x": np.float64(0.5), "y": [1, 2], "z": {"k": np.inf}, "w": 3, "v": "text",
        "figures": []}, smoke=False)
    assert (tmp_path / "a" / "numbers" / "07_demo.json").read_bytes() == direct.read_bytes()


def test_chapter_put_glues_under_the_chapter_tag(monkeypatch, tmp_path):
    import myst_nb

    glued = []
    monkeypatch.setattr(myst_nb, "glue", lambda k, v, display: glued.append((k, v, display)))
    ch = chapter.Chapter(tmp_path, "09_demo", smoke=True)
    ch.put("speed", 1.5)
    ch.glue("verbatim", "x")
    assert glued == [("c09_speed", 1.5, False), ("verbatim", "x", False)]
    assert ch.numbers == {"speed": 1.5}


# --------------------------------------------------------------------------- audit table
def _grid_rows(text):
    """Rows of a reStructuredText grid table: a list of cells, or a string for a spanning row."""
    lines = text.strip().splitlines()
    assert lines[0] == "```{eval-rst}" and lines[-1] == "```"
    border = lines[1]
    cuts = [i for i, ch in enumerate(border) if ch == "+"]
    rows, block = [], []
    for line in lines[2:-1]:
        if line.startswith("+"):
            rows.append(block)
            block = []
        else:
            assert len(line) == len(border)
            block.append(line)
    out = []
    for block in rows:
        if all(line[c] != "|" for line in block for c in cuts[1:-1]):
            out.append(" ".join(line[1:-1].strip() for line in block))
        else:
            out.append([" ".join(line[a + 1:b].strip() for line in block).strip()
                        for a, b in zip(cuts, cuts[1:])])
    return out


def _num(cell):
    return float(cell.replace("\u2212", "-"))


def test_grid_table_spans_and_wraps():
    text = audit_tables.grid_table(["a", "b"], [["1", "22"], "one two three four five six"])
    assert _grid_rows("```{eval-rst}\n" + text + "\n```") == [
        ["a", "b"], ["1", "22"], "one two three four five six"]


def test_audit_table_has_a_block_per_reading_and_a_row_per_number(rows, published):
    grid = _grid_rows(audit_tables.audit_table(rows, published))
    assert grid[0][1:] == ["reading", "emulated", "emulated, ode45 tol.", "exact",
                           "exact − reading", "emulated − reading"]
    k = 1
    for e, r in zip(published, rows):
        values = e["value"] if isinstance(e["value"], list) else [e["value"]]
        title, numbers, verdict = grid[k], grid[k + 1:k + 1 + len(values)], grid[
            k + 1 + len(values)]
        k += 2 + len(values)
        assert isinstance(title, str) and isinstance(verdict, str)
        assert verdict == f"*Verdict:* {r['verdict']}."
        exact = np.atleast_1d(r["exact"])
        for row, p, x in zip(numbers, values, exact):
            assert _num(row[1]) == p  # the reading as published
            em, em45, ex, d_ex, d_em = (_num(c) for c in row[2:])
            step = 10.0 ** -len(row[4].split(".")[1])
            assert abs(ex - x) <= step / 2 + 1e-12
            # the difference columns are exact - published and emulated - published
            assert abs(d_ex - (ex - p)) <= step and abs(d_em - (em - p)) <= step
    assert k == len(grid)


def test_audit_table_names_the_paper_panel_and_the_script_figure(rows, published):
    grid = _grid_rows(audit_tables.audit_table(rows, published))
    titles = [r for r in grid if isinstance(r, str) and not r.startswith("*Verdict")]
    assert titles[5] == "steering composite, end position (paper Fig. 6f, script fig. 6)"
    assert titles[6].endswith("(paper Fig. 6b, script fig. 10)")
    assert titles[0] == "S13 :math:`z^x` against :math:`u_2` (paper Fig. 5, script fig. 1)"
    labels = [r[0] for r in grid[2:5]]
    assert labels == [f":math:`u_2 = {u:g}`" for u in (0, 0.5, 1)]


def test_audit_table_of_an_unaudited_reading_shows_dashes(published):
    row = {"id": "new", "source": "paper text", "published": [1.0, 2.0], "emulated": None,
           "emulated_default_tol": None, "exact": None, "exact_minus_published": None,
           "emulated_minus_published": None, "verdict": "not audited"}
    grid = _grid_rows(audit_tables.audit_table([row], published))
    assert grid[1] == "new (paper text)"
    assert grid[2] == ["[0]", "1.0", "-", "-", "-", "-", "-"]
    assert grid[4] == "*Verdict:* not audited."


# --------------------------------------------------------------------------- gait table
def test_gait_table_rows_and_differences():
    cmp = audit.labelled_gait_comparison()
    lines = audit_tables.gait_comparison_table(cmp).splitlines()
    assert len(lines) == 2 + 3 * 12
    for k, r in enumerate(cmp):
        exact, emulated, diff = ([c.strip() for c in line.strip("|").split("|")]
                                 for line in lines[2 + 3 * k:5 + 3 * k])
        assert exact[0] == f"**{r['label']}**" and (exact[2], emulated[2], diff[2]) == (
            "exact", "emulated", "difference")
        assert emulated[1] == "$u_2 = ({:g}, {:g})$".format(*r["u2"])
        ex, em, d = (np.array([_num(v) for v in row[3:6]]) for row in (exact, emulated, diff))
        np.testing.assert_allclose(ex, gg.TwoBeatGait("trot", u1=r["u1"], u2=r["u2"])
                                   .net_displacement(), atol=5e-4)
        assert np.all(np.abs(d - (em - ex)) <= 1.0e-3 + 1e-12)
        turns = r["label"] in audit.TURNING_LABELS
        assert (exact[6] == "∞") == (not turns) and (emulated[6] == "∞") == (not turns)
        if turns:
            r_ex, r_em, r_d = (_num(row[6]) for row in (exact, emulated, diff))
            assert abs(r_d - (r_em - r_ex)) <= 1.0e-3 + 1e-12
            assert np.sign(r_ex) == np.sign(ex[2])  # signed: positive for a left turn
        else:
            assert diff[6] == "-"


def test_unexplained_lists_the_numbers_the_emulation_misses(rows, published):
    missed = audit_tables.unexplained(rows, published)
    for m in missed:  # each misses its reading by more than half a unit of the last digit
        assert m["gap"] > 0.5 * audit.last_digit(m["published"])
        assert m["gap"] == pytest.approx(abs(m["emulated"] - m["published"]))
    kept = {(r["id"], p) for r in rows for p in np.atleast_1d(r["published"])} - {
        (m["id"], m["published"]) for m in missed}
    for key, p in kept:
        r = next(x for x in rows if x["id"] == key)
        k = list(np.atleast_1d(r["published"])).index(p)
        assert abs(np.atleast_1d(r["emulated"])[k] - p) <= 0.5 * audit.last_digit(p) + 1e-12
    ids = {m["id"] for m in missed}
    assert "composite_end_xy" not in ids and "s13_slide_zx" in ids
    text = audit_tables.unexplained_list(missed)
    assert len(text.splitlines()) == len(missed)


# --------------------------------------------------------------------------- slide readings
def test_slide_readings_mirror_the_even_curves_and_keep_the_rotation(published):
    e = {x["id"]: x for x in published}
    got = audit_tables.slide_readings(published)
    u, v = got[0]
    assert u.tolist() == [-1.0, -0.5, 0.0, 0.5, 1.0]  # u2 = 0 once
    np.testing.assert_array_equal(v, v[::-1])
    assert v[2:].tolist() == e["s13_slide_zx"]["value"]
    u, v = got[2]
    th = e["s13_slide_ztheta"]
    assert u.tolist() == th["u2"] and v.tolist() == th["value"]


def test_script_figure_reads_the_source():
    assert audit_tables._script_figure("steerable live script, figure 10") == "script fig. 10"
    assert audit_tables._script_figure("paper text") == "paper text"
