"""End-to-end check of the chapter notebooks (slow).

The session fixture ``notebook_run`` executes every chapter notebook ``book/NN_name.ipynb``
once with papermill in smoke mode, two at a time: after the notebook's cell tagged
``parameters`` (which defines ``smoke = False`` and ``out_dir = "../build"``) papermill
injects ``smoke = True`` and ``out_dir`` = ``build/smoke/`` (tools/layout.py). The executed copies,
figures, numbers and recordings stay in ``build/smoke/`` for a look after a failure.
The generic tests check what every chapter must do: run to the end and write
``numbers/NN_name.json`` (a JSON object that says it was written by a smoke run) and at
least one figure ``figures/NN_*.png``.

A smoke run samples coarser grids than the book's full run, so a value that depends on the
resolution (a grid or sample count, an extremum over a grid, a fitted slope, a residual of
a quadrature) differs between the modes. The per-chapter checks compare such values only
within the mode that produced them: with another value of the same run, or with a bound
that holds at every resolution; never with a number taken from a full run.

The fixture ``notebook_numbers`` maps each notebook name (``"02_f_contours"``) to its
loaded numbers JSON, for the per-chapter assertions at the end of this file.

Run alone with ``python3 dev.py nox -- -s notebooks`` or, inside the venv,
``pytest -m slow tests/test_notebooks.py``.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path

import layout  # tools/, put on sys.path by conftest.py
import pytest

pytestmark = [pytest.mark.slow, pytest.mark.timeout(3600)]

NOTEBOOKS = layout.chapter_notebooks()
NAMES = [nb.stem for nb in NOTEBOOKS]
NO_NOTEBOOKS = f"no chapter notebooks in {layout.BOOK} yet"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CELL_TIMEOUT = 300  # seconds per cell in smoke mode
#: Environment variables under which a notebook test that cannot run fails instead of being
#: skipped: ``CI`` (set by .ci/run) and ``GEOGAIT_REQUIRE_NOTEBOOKS`` (set by the nox
#: ``notebooks`` session).  Locally, without them, a missing notebook is a skip.
REQUIRE_ENV = ("CI", "GEOGAIT_REQUIRE_NOTEBOOKS")


def missing(reason: str):
    """Skip, or in CI (:data:`REQUIRE_ENV`) fail: a test that cannot run must not pass there."""
    if any(os.environ.get(var, "").strip() not in ("", "0", "false") for var in REQUIRE_ENV):
        pytest.fail(f"{reason}; CI runs every notebook test, so this is a failure")
    pytest.skip(reason)


@dataclass
class NotebookRun:
    """Where the smoke run of all chapter notebooks wrote its outputs, and what failed."""

    build: Path
    errors: dict[str, str] = field(default_factory=dict)
    numbers: dict[str, dict] = field(default_factory=dict)


def _smoke_run(source: Path) -> str | None:
    """Execute ``source`` with papermill in smoke mode; return the error if it failed."""
    import papermill

    start = time.monotonic()
    error = None
    try:
        papermill.execute_notebook(
            source, layout.SMOKE / source.name, kernel_name="python3", cwd=layout.SMOKE,
            parameters={"smoke": True, "out_dir": str(layout.SMOKE)},
            execution_timeout=CELL_TIMEOUT, start_timeout=300, progress_bar=False)
    except Exception as exc:  # papermill's message names the cell and has its traceback
        error = f"{type(exc).__name__}: {exc}"
    seconds = time.monotonic() - start
    sys.stdout.write(f"  {source.stem}: {'FAILED' if error else 'ok'} in {seconds:.1f} s\n")
    return error


@pytest.fixture(scope="session")
def notebook_run(request) -> NotebookRun:
    """Smoke-run every chapter notebook once per test session, two at a time."""
    if not NOTEBOOKS:
        missing(NO_NOTEBOOKS)
    capture = request.config.pluginmanager.get_plugin("capturemanager")
    shutil.rmtree(layout.SMOKE, ignore_errors=True)
    layout.SMOKE.mkdir(parents=True)
    with capture.global_and_fixture_disabled() if capture else nullcontext():  # progress
        sys.stdout.write(f"\nsmoke runs into {layout.SMOKE}:\n")
        with ThreadPoolExecutor(2) as pool:
            errors = dict(zip(NAMES, pool.map(_smoke_run, NOTEBOOKS)))
    run = NotebookRun(layout.SMOKE, {name: e for name, e in errors.items() if e})
    for name in NAMES:
        path = run.build / "numbers" / f"{name}.json"
        if path.exists():
            run.numbers[name] = json.loads(path.read_text(encoding="utf-8"))
    return run


@pytest.fixture(scope="session")
def notebook_numbers(notebook_run) -> dict[str, dict]:
    """``{"NN_name": <numbers/NN_name.json loaded>}`` for every notebook that wrote one."""
    return notebook_run.numbers


def chapter(notebook_numbers: dict[str, dict], name: str) -> dict:
    """Numbers of chapter ``name``; skips the test if that notebook does not exist yet.

    A file in the ``geogait.book.chapter.write_numbers`` layout
    (``{"chapter": ..., "geogait_version": ..., "numbers": {...}}``) gives its inner
    ``"numbers"`` mapping; any other JSON object is returned as it is.
    """
    if name not in NAMES:
        missing(f"book/{name}.ipynb does not exist yet")
    assert name in notebook_numbers, f"{name}: numbers/{name}.json was not written"
    doc = notebook_numbers[name]
    if "chapter" in doc and isinstance(doc.get("numbers"), dict):
        return doc["numbers"]
    return doc


def _params(names):
    return names or [pytest.param(None, id="no-notebooks")]  # notebook_run: missing()


# --------------------------------------------------------------------------------------
# Generic checks, for every chapter notebook
# --------------------------------------------------------------------------------------


def test_all_notebooks_execute(notebook_run):
    """Every chapter notebook runs to the end in smoke mode."""
    assert not notebook_run.errors, "notebook execution failed:\n\n" + "\n\n".join(
        f"{name}: {error}" for name, error in notebook_run.errors.items())


@pytest.mark.parametrize("name", _params(NAMES))
def test_numbers_json_written(notebook_run, name):
    """The notebook wrote numbers/NN_name.json holding a JSON object."""
    path = notebook_run.build / "numbers" / f"{name}.json"
    assert path.exists(), f"{name}: did not write numbers/{name}.json"
    assert isinstance(notebook_run.numbers.get(name), dict), (
        f"{name}: numbers/{name}.json is not a JSON object")


@pytest.mark.parametrize("name", _params(NAMES))
def test_numbers_json_says_it_is_a_smoke_run(notebook_run, name):
    """The numbers JSON records the mode that wrote it (geogait.book.Chapter(smoke=...))."""
    doc = notebook_run.numbers.get(name)
    assert isinstance(doc, dict), f"{name}: no numbers/{name}.json"
    assert doc.get("smoke") is True, (
        f"{name}: numbers/{name}.json says smoke = {doc.get('smoke')!r} after a smoke run; "
        "pass smoke=smoke to geogait.book.Chapter")


@pytest.mark.parametrize("name", _params(NAMES))
def test_figure_png_written(notebook_run, name):
    """The notebook wrote at least one valid PNG figures/NN_*.png."""
    pngs = sorted((notebook_run.build / "figures").glob(f"{name[:3]}*.png"))
    assert pngs, f"{name}: wrote no figure figures/{name[:3]}*.png"
    for png in pngs:
        with png.open("rb") as fh:
            assert fh.read(8) == PNG_SIGNATURE, f"{name}: {png.name} is not a PNG file"


# --------------------------------------------------------------------------------------
# Per-chapter checks: NOTEBOOK AUTHORS, ADD YOUR ASSERTIONS BELOW.
#
# Use ``chapter(notebook_numbers, "NN_name")`` to get a notebook's numbers JSON (the test
# is skipped while that notebook does not exist). The values come from a SMOKE run: compare
# a resolution-dependent value only with another value of the same run or with a bound that
# holds at every resolution, never with a full run's number (see the module docstring).
# Example:
#
# def test_02_f_contours_numbers(notebook_numbers):
#     n = chapter(notebook_numbers, "02_f_contours")
#     assert n["max_abs_curl"] == pytest.approx(1.23, rel=0.05)
# --------------------------------------------------------------------------------------


# --- chapters 01-03 ---
# Sec. II of the paper, the four-bar (book/01_four_bar_connection, 02_f_contours, 03_panels).


def _ch(notebook_numbers, name: str) -> dict:
    """The ``numbers`` mapping of a chapter's numbers JSON (geogait.book.chapter.write_numbers layout)."""
    doc = chapter(notebook_numbers, name)
    return doc.get("numbers", doc)


def test_01_jacobian_matches_paper_eq1(notebook_numbers):
    n = _ch(notebook_numbers, "01_four_bar_connection")
    assert n["n_random"] > 0
    assert n["jacobian_max_err"] < 1e-12


def test_01_connection_solves_pfaffian_only_along_level_sets(notebook_numbers):
    n = _ch(notebook_numbers, "01_four_bar_connection")
    assert n["omega_g_rank"] == 3 and n["omega_rank"] == 4  # one admissible direction per shape
    assert n["connection_pinv_diff"] < 1e-12
    assert n["pfaffian_residual_tangent_max"] < 1e-10  # xi = -A DeltaAlpha_F keeps the feet pinned
    assert n["pfaffian_residual_normal_median"] > 1e-2  # motion across the level sets slips


def test_02_single_singular_shape_in_window_is_the_maximum(notebook_numbers):
    n = _ch(notebook_numbers, "02_f_contours")
    assert n["n_singular_in_window"] == 1
    (c,) = n["singular_in_window"]
    assert c["kind"] == "maximum"
    assert c["F"] == pytest.approx(16.0, abs=1e-9)  # feet 2 + 1 + 1 apart: F = 4^2
    assert max(abs(v) for v in c["alpha"]) < 1e-9
    assert n["F_grid_max"] <= c["F"] + 1e-9
    assert n["F_relative_frames"] == pytest.approx(n["F_library"], abs=1e-12)


def test_02_example_gait_closed_form_matches_ode_and_loops_close(notebook_numbers):
    n = _ch(notebook_numbers, "02_f_contours")
    assert n["closed_form_vs_ode"] < 1e-9
    assert n["loop_holonomy_residual"] < 1e-9  # a closed loop on a level set: no net motion
    assert n["loop_shape_residual"] < 1e-9
    assert n["level_set_period"] > n["t0"] + n["tpi"]  # the stance is a proper sub-arc
    assert n["foot_slip_max"] < 1e-9 and n["F_drift_max"] < 1e-9
    assert n["end_vs_group_power"] < 1e-9


def test_02_example_gait_is_centred_on_the_diagonal_and_translates(notebook_numbers):
    n = _ch(notebook_numbers, "02_f_contours")
    a0, api, ast = n["alpha_0"], n["alpha_pi"], n["alpha_star"]
    assert ast[0] == pytest.approx(ast[1], abs=1e-12)
    assert abs(n["theta_panel_at_alpha_star"]) < 1e-12
    assert api == pytest.approx(a0[::-1], abs=1e-9)  # mirror images across alpha_1 = alpha_2
    z = n["z_closed_form"]
    assert abs(z[2]) < 1e-10 and (z[0] ** 2 + z[1] ** 2) ** 0.5 > 0.1


def test_03_panel_symmetries_follow_the_mechanism_mirrors(notebook_numbers):
    """Half-turn (swap) gives dz -> (x, y, -theta); mirror in the body y axis gives (x, -y, theta)."""
    n = _ch(notebook_numbers, "03_panels")
    tol = n["symmetry_tol"]
    expected = {"x_diag": "symmetric", "y_diag": "symmetric", "theta_diag": "skew-symmetric",
                "x_anti": "symmetric", "y_anti": "skew-symmetric", "theta_anti": "symmetric"}
    for key, parity in expected.items():
        m = n["symmetry"][key]
        held, broken = (("even_violation", "odd_violation") if parity == "symmetric"
                        else ("odd_violation", "even_violation"))
        assert m[held] < tol, key
        assert m[broken] > 1e-2, key  # the panel is not identically zero
        assert m["parity"] == parity, key
        if m["claim"] is not None:
            as_written = m["finding"] == "holds as written"
            assert as_written == (m["claim"] == parity), key


def test_03_centred_stance_half_rotations_cancel(notebook_numbers):
    n = _ch(notebook_numbers, "03_panels")
    a, b = n["theta_half_first"], n["theta_half_second"]
    assert abs(a) > 1e-3 and a * b < 0
    assert abs(n["theta_half_sum"]) < 1e-10
    assert abs(n["theta_whole"]) < 1e-10
    assert n["halves_composed_vs_whole"] < 1e-10


def test_03_off_centre_window_rotates(notebook_numbers):
    n = _ch(notebook_numbers, "03_panels")
    assert n["offcentre_t0"] != n["offcentre_tpi"]
    assert abs(n["offcentre_theta"]) > 1e-3
    assert n["offcentre_additivity"] < 1e-10  # SO(2) part of SE(2) composes additively
    assert n["sweep_odd_violation"] < 1e-9
    for d, th in zip(n["sweep_offsets"], n["sweep_theta"]):
        assert (abs(th) > 1e-3) == (abs(d) > 1e-9)
    assert n["theta_quadrature_vs_closed_form"] < 1e-3


def test_01_example_stance_runs_clockwise_against_the_flow_as_the_chapter_says(notebook_numbers):
    """The example stance is the reverse of the paper's anticlockwise "+" example (Fig. 2f).

    The chapter's words for its direction ("clockwise") are glued from these numbers, so
    the prose and the geometry cannot drift apart.
    """
    n = _ch(notebook_numbers, "01_four_bar_connection")
    assert n["example_stance_along_flow"] == pytest.approx(-1.0, abs=1e-6)  # against the field
    assert n["example_stance_winding"] < -0.5  # turns clockwise around the maximum of F
    assert n["example_stance_sense"] == "clockwise"


def test_02_anticlockwise_stance_gives_the_group_inverse(notebook_numbers):
    """The same arc run anticlockwise, along DeltaAlpha_F like the paper's "+" example
    (u1 = -1), moves the body by z^-1."""
    import numpy as np

    from geogait.mechanics import se2

    n = _ch(notebook_numbers, "02_f_contours")
    z, zp = np.array(n["z_closed_form"]), np.array(n["z_anticlockwise"])
    assert np.allclose(zp, se2.inverse(z), atol=1e-12)
    assert np.allclose(se2.compose(z, zp), 0.0, atol=1e-12)  # one after the other: no motion
    assert z[1] < -0.1 < 0.1 < zp[1]  # ours runs along -y, the anticlockwise one along +y
    assert n["anticlockwise_vs_inverse"] < 1e-12


def test_01_summed_body_velocities_are_not_the_displacement(notebook_numbers):
    """-int A dalpha adds body-frame velocities; only its rotation is the displacement's.

    Independent checks: the ODE reconstruction of chapter 1 equals chapter 2's closed form;
    turning each velocity by the heading accrued so far turns the sum into the
    reconstruction; around a closed level set the reconstruction closes, the sum does not.
    """
    import numpy as np

    n = _ch(notebook_numbers, "01_four_bar_connection")
    n2 = _ch(notebook_numbers, "02_f_contours")
    total, rec = np.array(n["velocity_sum_stance"]), np.array(n["reconstruction_stance_ode"])
    assert np.allclose(rec, n2["z_closed_form"], atol=1e-9)  # two methods, two chapters
    assert abs(total[2] - rec[2]) < 1e-9  # rotations commute: theta is exact
    assert np.max(np.abs(total[:2] - rec[:2])) > 0.05  # translations are not
    assert n["velocity_sum_vs_reconstruction_xy"] == pytest.approx(
        np.max(np.abs(total[:2] - rec[:2])), abs=1e-12)
    assert np.allclose(n["velocity_sum_stance_turned"], rec, atol=1e-8)
    loop = np.array(n["velocity_sum_loop"])
    assert abs(loop[2]) < 1e-9 and np.hypot(loop[0], loop[1]) > 0.1  # not zero round a loop
    assert np.max(np.abs(n["reconstruction_loop_ode"])) < 1e-9  # holonomy: the body returns
    assert n["level_set_period"] == pytest.approx(n2["level_set_period"], abs=1e-9)


def test_02_singular_shapes_admit_every_shape_velocity_to_first_order(notebook_numbers):
    """At a critical point of F omega loses rank: nothing slips to first order (rank-nullity:
    a rank-3 4x5 matrix has a 2-D null space, against 1-D at the generic shape of ch. 1)."""
    n = _ch(notebook_numbers, "02_f_contours")
    n1 = _ch(notebook_numbers, "01_four_bar_connection")
    ranks = n["pfaffian_rank_at_critical_points"]
    assert len(ranks) == n["n_critical"] and set(ranks) == {3}
    assert n1["omega_rank"] == 4  # generic shape: one admissible direction
    assert n["pfaffian_null_dim_at_maximum"] == 5 - 3
    assert n["admissible_shape_dims_at_maximum"] == 2  # every shape direction
    assert n["pfaffian_residual_unit_shape_velocities_at_maximum"] < 1e-12


def test_02_grid_maximum_is_the_singular_maximum(notebook_numbers):
    """An odd symmetric grid contains the origin, so its largest F is F(0) = (1 + 2 + 1)^2."""
    n = _ch(notebook_numbers, "02_f_contours")
    assert n["grid"] % 2 == 1 and n["grid_has_origin"] is True
    assert n["F_grid_max"] == pytest.approx((1 + 2 + 1) ** 2, abs=1e-12)


def test_03_negating_u1_keeps_the_rotation_of_an_off_centre_window(notebook_numbers):
    """With t0 != tpi, u1 = -1 covers the window mirrored about alpha*, not the same arc
    reversed; the theta-panel is odd under that mirror, so the rotation keeps its sign."""
    n = _ch(notebook_numbers, "03_panels")
    assert n["offcentre_t0"] != n["offcentre_tpi"]
    th, th_neg = n["offcentre_theta"], n["offcentre_theta_u1_minus1"]
    assert abs(th) > 1e-3
    assert th_neg == pytest.approx(th, abs=1e-9)  # not -th, which reversing the arc gives


# --- end chapters 01-03 ---


# --- what a reader sees (issue 10): every chapter ---
# The executed smoke notebooks (build/smoke/NN_name.ipynb) and the sources.

RESTYLED_01_04 = ["01_four_bar_connection", "02_f_contours", "03_panels", "04_trot"]
RESTYLED_05_07 = ["05_control_knobs", "06_anisotropy", "07_steering"]
READER_CHECKED = RESTYLED_01_04 + RESTYLED_05_07 + [
    "08_reproduction_audit", "09_gaits_and_bodies", "10_planning"]
PLUMBING = ("remove-cell", "remove-input")
CODE_WIDTH = 76  # characters of code that fit the book's column without a scroll bar
CELL_LINES = 12


def _executed(notebook_run, name):
    import nbformat

    if name not in NAMES:
        missing(f"book/{name}.ipynb does not exist yet")
    return nbformat.read(notebook_run.build / f"{name}.ipynb", as_version=4)


def _visible_outputs(nb):
    """Text of every output a reader sees (cells not tagged remove-cell / remove-output)."""
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        if cell.cell_type != "code" or "remove-cell" in tags or "remove-output" in tags:
            continue
        for out in cell.get("outputs", []):
            if out.get("output_type") == "stream":
                yield out.get("text", "")
            else:
                yield str(out.get("data", {}).get("text/plain", ""))


@pytest.mark.parametrize("name", READER_CHECKED)
def test_no_output_prints_a_path_or_debug_structure(notebook_run, name):
    """No PosixPath, no build folder, no raw key lists or dicts of formatted strings."""
    import re

    for text in _visible_outputs(_executed(notebook_run, name)):
        assert "PosixPath" not in text and "WindowsPath" not in text, text[:200]
        assert str(notebook_run.build) not in text and "/build/" not in text, text[:200]
        assert not re.search(r"\[('[^']*', )+'[^']*'\]", text), f"a printed key list: {text[:200]}"
        assert not re.search(r"\{'[^']+': '[^']*'", text), f"a printed dict of strings: {text[:200]}"
        assert not re.search(r"<matplotlib\.[\w.]+ (object )?at 0x", text), text[:200]


@pytest.mark.parametrize("name", READER_CHECKED)
def test_plumbing_is_hidden_and_visible_cells_are_short(name):
    """Parameters, smoke switch and imports are tagged away; shown cells fit the column."""
    import re

    import nbformat

    nb = nbformat.read(layout.BOOK / f"{name}.ipynb", as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    params = [c for c in code if "parameters" in c.metadata.get("tags", [])]
    assert len(params) == 1 and "remove-cell" in params[0].metadata.tags
    for cell in code:
        tags = cell.metadata.get("tags", [])
        src = cell.source
        plumbing = (re.search(r"\bch\.(write|figure|animation|put|record|glue)\(", src)
                    or "import " in src and "Markdown" not in src and "HTML" not in src)
        if plumbing:
            assert any(t in tags for t in PLUMBING), f"{name}: plumbing shown:\n{src[:300]}"
        if any(t in tags for t in PLUMBING):
            continue
        lines = [ln for ln in src.splitlines() if ln.strip()]
        assert len(lines) <= CELL_LINES, f"{name}: a shown cell of {len(lines)} lines:\n{src}"
        wide = [ln for ln in lines if len(ln) > CODE_WIDTH]
        assert not wide, f"{name}: lines wider than the column: {wide}"


@pytest.mark.parametrize("name", READER_CHECKED)
def test_captions_name_the_paper_panel_and_carry_alt_text(name):
    """Every glued figure and animation has a label, alt text, and a caption naming its
    paper panel."""
    import re

    import nbformat

    nb = nbformat.read(layout.BOOK / f"{name}.ipynb", as_version=4)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    figures = re.findall(r"```\{glue:figure\}[^\n]*\n(.*?)```", text, flags=re.S)
    assert figures, f"{name}: no figures"
    for body in figures:
        assert re.search(r"^:name: (fig|anim)-", body, flags=re.M), body[:200]
        alt = re.search(r"^:alt: (.+)$", body, flags=re.M)
        assert alt and len(alt.group(1)) > 20, body[:200]
        caption = " ".join(body.split("\n\n", 1)[-1].split())
        assert "paper Fig." in caption or "no counterpart in the paper" in caption, caption[:200]
    assert not re.search(r"CONVENTIONS(\.md)?,? section", text), "link the conventions page"
    # the paper's equations are cited as "paper eq. N", never as a bare "eq. (N)"
    assert not re.search(r"(?<![Pp]aper )\beq\. \(?\d", text), re.findall(r".{30}eq\. \(?\d", text)


# --- end what a reader sees ---


# --- chapters 04-05 ---
# Sec. III of the paper, the rigid quadruped's trot and its control knobs
# (book/04_trot, 05_control_knobs).


def _nums(notebook_numbers, name: str) -> dict:
    doc = chapter(notebook_numbers, name)
    return doc.get("numbers", doc)


def test_04_forward_trot_is_a_pure_forward_translation(notebook_numbers):
    n = _nums(notebook_numbers, "04_trot")
    x, y, th = n["z"]
    assert abs(x) < 1e-10 and abs(th) < 1e-10
    assert y > 0


def test_04_subgaits_push_forward_equally_and_sideways_oppositely(notebook_numbers):
    n = _nums(notebook_numbers, "04_trot")
    (xa, ya, tha), (xb, yb, thb) = n["z13"], n["z24"]
    assert abs(ya - yb) < 1e-10 and ya > 0
    assert abs(xa + xb) < 1e-10 and abs(xa) > 1e-3  # a real sideways push, cancelled by the other
    assert abs(tha) < 1e-10 and abs(thb) < 1e-10
    assert n["sum_minus_product"] < 1e-12  # no rotation in z13: the group product is the sum


def test_04_closed_form_matches_ode(notebook_numbers):
    n = _nums(notebook_numbers, "04_trot")
    assert n["ode_minus_closed_form_subgaits"] < 1e-9
    assert n["ode_minus_closed_form_net"] < 1e-9


def test_04_five_cycle_pose_is_the_group_power(notebook_numbers):
    import numpy as np

    from geogait.mechanics import se2

    n = _nums(notebook_numbers, "04_trot")
    want = se2.power(np.array(n["z"]), n["cycles"])
    got = np.array(n["final_pose"])
    assert np.max(np.abs(got[:2] - want[:2])) < 1e-9
    assert abs(se2.wrap(got[2] - want[2])) < 1e-9
    assert n["final_minus_power"] < 1e-9


def test_04_literal_negative_path_lengths_give_the_backward_trot(notebook_numbers):
    n = _nums(notebook_numbers, "04_trot")
    assert abs(n["z_backward_literal_t0"][1] + n["z"][1]) < 1e-9


def test_04_two_beat_panel_integral_rotation_exact_translation_first_order(notebook_numbers):
    n = _nums(notebook_numbers, "04_trot")
    px, py, pth = n["panel_integral"]
    assert abs(pth) < 1e-10 and abs(px) < 1e-10  # rotations commute; x cancels by symmetry
    assert n["theta_excursion"] > 1e-2  # the body yaws within a stance ...
    assert abs(py - n["z"][1]) > 1e-3  # ... so body-frame velocities do not simply add up
    assert n["rotated_panel_error"] < 1e-8  # rotated into a fixed frame they do
    assert n["quad_convergence"] < 1e-9
    assert n["two_beat_x_max"] < 1e-10
    assert n["swing_pairing_error"] < 1e-9  # dz24(-tau) is where legs 2, 4 are at phase tau


def test_04_figures_saved(notebook_numbers):
    n = _nums(notebook_numbers, "04_trot")
    assert {"04_fig3a_generic_quadruped", "04_fig3b_fiducial_quadruped", "04_fig4a_F_contours",
            "04_fig4b_trot_trajectory", "04_fig4b_pose_vs_cycles", "04_fig4cd_subpanels",
            "04_fig4e_two_beat_panel_shape", "04_fig4f_two_beat_panel_phase"} <= set(n["figures"])


def test_05_scaling_forward_step_grows_with_u1_and_never_rotates(notebook_numbers):
    n = _nums(notebook_numbers, "05_control_knobs")
    ys = n["y_by_increasing_u1"]
    assert len(ys) >= 4 and all(b > a for a, b in zip(ys, ys[1:]))
    for v in n["scaling"]:
        assert abs(v["z"][2]) < 1e-10
        assert v["r"] == "inf"


def test_05_sliding_rotation_sign_follows_u2(notebook_numbers):
    n = _nums(notebook_numbers, "05_control_knobs")
    for v in n["sliding"]:
        th, r = v["z"][2], v["r"]
        assert abs(th) > 1e-3 and (th > 0) == (v["u2"] > 0)
        assert isinstance(r, float) and (r > 0) == (v["u2"] > 0)
    assert n["theta_u2_plus1"] > 0 > n["theta_u2_minus1"]
    assert abs(n["theta_u2_plus1"] + n["theta_u2_minus1"]) < 1e-9  # theta-panel odd about alpha*


def test_05_rotation_is_the_theta_panel_integral(notebook_numbers):
    n = _nums(notebook_numbers, "05_control_knobs")
    assert n["theta_integral_error"] < 1e-9
    assert abs(n["theta_slope_fd"] - n["theta_slope_predicted"]) < 0.05 * abs(n["theta_slope_predicted"])
    assert n["sum_minus_product_u2_plus1"] > 1e-3  # with rotation the paper's sum is not exact


def test_05_u1_flip_gives_the_group_inverse(notebook_numbers):
    n = _nums(notebook_numbers, "05_control_knobs")
    assert n["u1_flip_inverse_residual"] < 1e-12


def test_04_four_units_are_two_between_hips_plus_a_leg_each_side(notebook_numbers):
    n = _nums(notebook_numbers, "04_trot")
    assert n["hip_span"] == pytest.approx(2.0, abs=1e-12)  # unit hip offsets: -1 to 1
    leg = 1.0
    assert n["foot_span_legs_out"] == pytest.approx(n["hip_span"] + 2 * leg, abs=1e-12)
    assert n["foot_span_legs_fore_aft"] == pytest.approx(n["hip_span"] + 2 * leg, abs=1e-12)


def test_05_theta_slope_in_u2_is_first_order(notebook_numbers):
    """The rotation is the theta-panel integral: linear in u2 near 0, with the slope that
    differentiating the window predicts (no second-order bracket term)."""
    n = _nums(notebook_numbers, "05_control_knobs")
    pred = n["theta_slope_predicted"]
    assert abs(pred) > 0.05
    assert n["theta_slope_small_step"] == pytest.approx(pred, rel=1e-3)
    th = {v["u2"]: v["z13"][2] for v in n["sliding"]}
    for u in (0.5, 1.0):  # still close to linear over the input range
        assert th[u] / u == pytest.approx(pred, rel=0.05)


def test_05_sum_misses_the_product_only_in_translation(notebook_numbers):
    """z13 z24 - (z13 + z24) = ((R(theta13) - I) z24_xy, 0): the bracket part is translational."""
    import numpy as np

    from geogait import se2

    n = _nums(notebook_numbers, "05_control_knobs")
    (row,) = [v for v in n["sliding"] if v["u2"] == 1.0]
    z13, z = np.array(row["z13"]), np.array(row["z"])
    z24 = se2.compose(se2.inverse(z13), z)
    want = 2 * abs(np.sin(z13[2] / 2)) * np.hypot(z24[0], z24[1])
    assert n["sum_minus_product_u2_plus1_theta"] < 1e-12
    assert n["sum_minus_product_u2_plus1_xy"] == pytest.approx(want, rel=1e-9)
    assert n["sum_minus_product_u2_plus1_formula"] == pytest.approx(want, rel=1e-9)
    assert want > 0.1


def test_05_negating_u1_reverses_a_subgait_only_for_an_even_window(notebook_numbers):
    """t0 != tpi: u1 = -1 covers the window (-t0, tpi), not (-tpi, t0) reversed. Its
    displacement is the inverse of the subgait with t0 and tpi exchanged, not of u1 = +1."""
    import numpy as np

    from geogait import se2

    n = _nums(notebook_numbers, "05_control_knobs")
    t0, tpi = n["uneven_t0"], n["uneven_tpi"]
    assert t0 != tpi
    wp, wm = n["uneven_window_u1_plus1"], n["uneven_window_u1_minus1"]
    assert sorted(wp) != pytest.approx(sorted(wm))  # a different arc ...
    assert abs(wp[1] - wp[0]) == pytest.approx(t0 + tpi) == abs(wm[1] - wm[0])  # ... as long
    zp, zm = np.array(n["uneven_z_u1_plus1"]), np.array(n["uneven_z_u1_minus1"])
    assert np.max(np.abs(zm - se2.inverse(zp))) > 1e-2
    assert np.allclose(zm, se2.inverse(n["uneven_z_swapped_u1_plus1"]), atol=1e-12)
    assert abs(zp[2]) > 1e-3 and zm[2] == pytest.approx(zp[2], abs=1e-9)  # mirror: same turn
    assert n["uneven_minus1_vs_inverse"] > 1e-2 and n["uneven_minus1_vs_swapped_inverse"] < 1e-12


def test_05_figures_saved(notebook_numbers):
    n = _nums(notebook_numbers, "05_control_knobs")
    assert {"05_fig5a_scaling", "05_fig5b_sliding"} <= set(n["figures"])


# --- end chapters 04-05 ---


# --- chapters 06-07 ---
def _finite(v):
    """A numbers-JSON value as float ("inf"/"-inf" strings and None become inf/nan)."""
    return float("nan") if v is None else float(v)


def test_06_scaling_field_never_turns_and_sum_is_exact(notebook_numbers):
    n = chapter(notebook_numbers, "06_anisotropy")
    assert n["scaling_theta_max"] < 1e-10
    assert n["scaling_subgait_theta_max"] < 1e-10
    # pure translations commute: the paper's sum equals the group product
    assert n["scaling_sum_vs_product_max"] < 1e-10


def test_06_scaling_zero_contours_lie_on_the_diagonals(notebook_numbers):
    n = chapter(notebook_numbers, "06_anisotropy")
    assert n["scaling_x_on_diag"] < 1e-10  # equal scalings: no sideways motion
    assert n["scaling_y_on_anti"] < 1e-10  # opposite scalings: no fore-aft motion
    assert n["scaling_x_max"] > 0.1 and n["scaling_y_max"] > 0.1  # the fields are not trivial


def test_06_speed_gaits_ordered_slowest_to_fastest(notebook_numbers):
    n = chapter(notebook_numbers, "06_anisotropy")
    gains = [u[0] for u in n["speed_u1"]]
    assert all(u[0] == u[1] for u in n["speed_u1"])  # on the speed axis
    assert gains == sorted(gains)
    y, v = n["speed_y_per_cycle"], n["speed_avg_per_cycle"]
    assert all(a > 0 for a in y)
    assert all(a < b for a, b in zip(v, v[1:]))
    assert n["speed_order_slow_to_fast"] == n["speed_labels"]
    # straight course: the average over the cycles is the per-cycle displacement
    assert v == pytest.approx(y, rel=1e-9)


def test_06_translational_anisotropy(notebook_numbers):
    n = chapter(notebook_numbers, "06_anisotropy")
    assert n["anisotropy_a"] == [0.1, 0.4, 0.7]
    for x, y, r in zip(n["anisotropy_max_abs_x"], n["anisotropy_max_abs_y"], n["anisotropy_ratio"]):
        assert r > 1 and r == pytest.approx(y / x)
    assert n["anisotropy_square_ratio"] > 1
    assert n["course_theta_max"] < 1e-10  # circles of scaling gains never turn the body
    # fore-aft motion is first order in the gain, sideways motion higher order
    assert n["anisotropy_slope_y"] == pytest.approx(1.0, abs=0.1)
    assert n["anisotropy_slope_x"] > 2.5


def test_06_anisotropy_depends_on_the_reference_shape(notebook_numbers):
    """Along the theta-panel's zero contour the sideways step is first order in the gain
    wherever S13's x-panel is not zero; at alpha* = 0, where it is, third order.

    Cross-check: to first order a subgait moves by -u1 (t0 + tpi) dz(alpha*), so the
    forward/sideways ratio is |dz_y / dz_x| at alpha*, and the sideways trot (-a, a) steps
    2 a (t0 + tpi) |dz_x| (the two mirror subgaits add).
    """
    import numpy as np

    n = chapter(notebook_numbers, "06_anisotropy")
    c = np.array(n["reference_c"])
    fwd, side = np.array(n["reference_forward"]), np.array(n["reference_sideways"])
    ratio, dz = np.array(n["reference_ratio"]), np.array(n["reference_dz13"])
    a, t = n["reference_gain"], 0.8 + 0.8
    assert np.allclose(ratio, fwd / side)
    assert np.max(np.abs(dz[:, 2])) < 1e-12  # every alpha* = (c, c) is on the zero contour
    assert n["reference_theta_max"] < 1e-10  # ... so these trots never turn
    k0, k4 = int(np.flatnonzero(c == 0.0)[0]), int(np.flatnonzero(c == 0.4)[0])
    assert abs(dz[k0, 0]) < 1e-12 and ratio[k0] > 100
    assert side[k4] == pytest.approx(2 * a * t * abs(dz[k4, 0]), rel=0.05)
    assert fwd[k4] == pytest.approx(2 * a * t * abs(dz[k4, 1]), rel=0.05)
    assert ratio[k4] == pytest.approx(abs(dz[k4, 1] / dz[k4, 0]), rel=0.05)
    assert ratio[k4] < 5
    far = np.abs(c) >= 0.2
    assert np.allclose(ratio[far], np.abs(dz[far, 1] / dz[far, 0]), rtol=0.08)
    half_side = n["reference_half_gain_sideways_ratio"]
    assert half_side["0.4"] == pytest.approx(0.5, abs=0.03)  # first order
    assert half_side["0"] == pytest.approx(0.5 ** 3, abs=0.02)  # third order
    for v in n["reference_half_gain_forward_ratio"].values():
        assert v == pytest.approx(0.5, abs=0.03)


def test_06_speed_run_ends_are_the_exact_steps_not_the_published_ones(notebook_numbers):
    import numpy as np

    n = chapter(notebook_numbers, "06_anisotropy")
    ends = np.cumsum([y * k for y, k in zip(n["speed_y_per_cycle"], n["speed_run_cycles"])])
    assert n["speed_end_y"] == pytest.approx(list(ends), abs=1e-9)  # straight course
    pub = n["speed_published_end_y"]
    assert len(pub) == 3
    assert all(abs(e - p) > 0.01 for e, p in zip(n["speed_end_y"], pub))


def test_07_forward_trot_turns_only_across_the_diagonal(notebook_numbers):
    n = chapter(notebook_numbers, "07_steering")
    assert n["forward_theta_max_diag"] < 1e-10
    lo, hi = n["forward_theta_anti_ends"]  # at (-1, 1) and (1, -1)
    # the sign: S13 turns with u2_13, S24 against u2_24 (tests/test_gaits.py, from the
    # published reading s13_slide_ztheta): clockwise at (-1, 1), anticlockwise at (1, -1)
    assert lo < -1e-2 and hi > 1e-2
    assert n["forward_theta_max_anti"] >= max(abs(lo), abs(hi)) - 1e-12


def test_07_right_trot_diagonals_swap_roles(notebook_numbers):
    n = chapter(notebook_numbers, "07_steering")
    assert n["right_theta_max_anti"] < 1e-10
    lo, hi = n["right_theta_diag_ends"]  # at (-1, -1) and (1, 1)
    assert lo > 1e-2 and hi < -1e-2  # u1_13 = -1 reverses S13's turn (conventions C7)
    assert min(n["right_x_range"]) > 0  # still displacing to the right everywhere


def test_07_turning_radius_matches_circle_through_cycle_ends(notebook_numbers):
    n = chapter(notebook_numbers, "07_steering")
    assert len(n["turning_labels"]) == 8  # gaits 5-8 and 11-14 rotate
    assert n["turning_radius_fit_rel_err_max"] < 1e-6
    for z, r in zip(n["gait_z"], n["gait_turning_radius"]):
        r = _finite(r)
        if abs(z[2]) < 1e-12:
            assert r == float("inf")
        else:  # signed: positive for an anticlockwise turn
            assert (r > 0) == (z[2] > 0)


def test_07_sum_is_wrong_only_for_rotating_gaits(notebook_numbers):
    n = chapter(notebook_numbers, "07_steering")
    diff = dict(zip(n["gait_labels"], n["sum_vs_product"]))
    assert diff[4] < 1e-10 and diff[10] < 1e-10
    for label in n["turning_labels"]:
        assert diff[label] > 1e-3


def test_07_fast_evaluator_matches_ode(notebook_numbers):
    n = chapter(notebook_numbers, "07_steering")
    assert len(n["fast_vs_ode"]) == 12
    assert n["fast_vs_ode_max"] < 1e-9


def test_07_composite_turns_cancel(notebook_numbers):
    n = chapter(notebook_numbers, "07_steering")
    assert n["composite_labels"] == list(range(4, 16))
    assert abs(n["composite_final_pose"][2]) < 1e-9  # every turn is undone by its mirror gait


def test_07_sliding_rotation_commutes_and_the_bracket_is_translational(notebook_numbers):
    """Over the sliding square the product and the paper's sum share their rotation (SO(2)
    commutes) and differ in translation; the rotation is first order in the slides, with
    twice the slope of one slid subgait (chapter 5's analytic slope)."""
    n = chapter(notebook_numbers, "07_steering")
    n5 = _nums(notebook_numbers, "05_control_knobs")
    for trot in ("forward", "right"):
        assert n[f"{trot}_sum_theta_diff"] < 1e-12
        assert n[f"{trot}_sum_xy_diff"] > 0.05
    assert n["forward_theta_slope_anti"] == pytest.approx(2 * n5["theta_slope_predicted"], rel=0.01)


def test_07_negating_u1_13_negates_its_rotation_because_t0_equals_tpi(notebook_numbers):
    import numpy as np

    n = chapter(notebook_numbers, "07_steering")
    th, u2 = np.array(n["s13_theta_u1_plus1"]), np.array(n["s13_theta_u1_flip_slides"])
    assert np.max(np.abs(th)) > 0.1 and np.allclose(th, -th[::-1], atol=1e-12)  # odd in u2
    assert np.allclose(u2, -u2[::-1])
    assert n["s13_theta_u1_flip_residual"] < 1e-12


def test_07_only_the_cycle_ends_lie_on_the_turning_circle(notebook_numbers):
    n = chapter(notebook_numbers, "07_steering")
    assert n["turning_radius_fit_rel_err_max"] < 1e-6
    off = n["path_off_circle"]
    assert len(off) == len(n["turning_labels"]) and min(off) > 1e-2  # the path wobbles
    assert n["path_off_circle_max"] == max(off)


def test_07_composite_end_differs_from_the_published_one(notebook_numbers):
    import math

    n = chapter(notebook_numbers, "07_steering")
    (x, y, _), (px, py) = n["composite_final_pose"], n["composite_published_end_xy"]
    assert n["composite_end_gap"] == pytest.approx(math.hypot(x - px, y - py), abs=1e-12)
    assert n["composite_end_gap"] > 1.0  # far beyond the last digit of the reading


# --- end chapters 06-07 ---


# --- chapter 08 ---
# The reproduction audit (book/08_reproduction_audit): every published reading beside the
# authors' bookkeeping emulated and the exact value.


def test_08_audit_covers_every_published_reading(notebook_numbers):
    from geogait import audit

    n = chapter(notebook_numbers, "08_reproduction_audit")
    published = audit.load_published()
    assert [r["id"] for r in n["audit"]] == [e["id"] for e in published]
    assert n["n_published"] == len(published)
    for r, e in zip(n["audit"], published):
        assert r["published"] == e["value"] and r["verdict"]


def test_08_exact_column_is_what_the_library_computes_independently(notebook_numbers):
    import numpy as np

    import geogait as gg
    from geogait.gaits import control
    from geogait.mechanics import se2

    rows = {r["id"]: r for r in chapter(notebook_numbers, "08_reproduction_audit")["audit"]}
    traj, _ = control.labelled_run(range(4, 16), n_per_cycle=4)  # a sampled trajectory
    np.testing.assert_allclose(rows["composite_end_xy"]["exact"], traj.pose[-1, :2], atol=1e-9)
    g = np.zeros(3)
    for r, y in zip(control.labelled_gaits(range(1, 4)), rows["speed_boxes_y"]["exact"]):
        g = se2.compose(g, gg.TwoBeatGait("trot", u1=r["u1"]).net_displacement(r["cycles"]))
        assert abs(y - g[1]) < 1e-9
    s13 = gg.rigid_quadruped().stance(1, 3)
    for key, k in (("s13_slide_zx", 0), ("s13_slide_zy", 1), ("s13_slide_ztheta", 2)):
        u2s = {"s13_slide_zx": (0.0, 0.5, 1.0), "s13_slide_zy": (0.5, 1.0),
               "s13_slide_ztheta": (-0.5, 0.5)}[key]
        for u2, v in zip(u2s, rows[key]["exact"]):
            # lateral S13 (flow reversed) is the library's u1 = -1 with the slide negated
            z = gg.Subgait(s13, u1=-1.0, u2=-u2).displacement(method="ode")
            assert abs(v - z[k]) < 1e-9


def test_08_emulation_lands_within_001_of_the_readings(notebook_numbers):
    import numpy as np

    n = chapter(notebook_numbers, "08_reproduction_audit")
    rows = {r["id"]: r for r in n["audit"]}
    for key in ("composite_end_xy", "speed_boxes_y", "s13_slide_zx", "s13_slide_zy",
                "s13_slide_ztheta"):
        gap = np.abs(np.subtract(rows[key]["emulated"], rows[key]["published"]))
        assert gap.max() < 0.01, key
    # the composite: the emulation reproduces the reading to its last digit, exact does not
    comp = rows["composite_end_xy"]
    assert np.abs(np.subtract(comp["emulated"], comp["published"])).max() <= 0.005
    assert np.hypot(*np.subtract(comp["exact"], comp["published"])) > 1.0
    assert comp["verdict"].startswith("bookkeeping explains it")
    # the default tolerances change the emulation far below the readings' last digits
    assert n["tol_gap_max"] < 1e-4
    assert n["n_negative_scaling"] == 0  # no labelled gait has -1 < u1 < 0


def test_08_gait_table_exact_column_is_the_net_displacement(notebook_numbers):
    import numpy as np

    import geogait as gg

    n = chapter(notebook_numbers, "08_reproduction_audit")
    assert [r["label"] for r in n["gaits"]] == list(range(4, 16))
    for r in n["gaits"]:
        gait = gg.TwoBeatGait("trot", u1=r["u1"], u2=r["u2"])
        np.testing.assert_allclose(r["exact"], gait.net_displacement(method="ode"), atol=1e-9)
        assert abs(r["emulated"][2] - r["exact"][2]) < 1e-9  # the bookkeeping keeps rotations
        radius = r["radius_exact"]
        if abs(r["exact"][2]) < 1e-12:
            assert radius == "inf" and r["radius_emulated"] == "inf"
        else:  # eq. 16, signed like the rotation
            xy = np.hypot(*r["exact"][:2])
            assert abs(radius - xy / (2 * np.sin(r["exact"][2] / 2))) < 1e-9 * abs(radius)
    # whole-path windows (gaits 4, 9, 10, 15) are exact; the steering gaits are not
    assert n["gait_exact_labels"] == [4, 9, 10, 15]
    moved = dict(zip(range(4, 16), n["gait_xy_difference"]))
    assert all(moved[k] > 1e-2 for k in (5, 6, 7, 8, 11, 12, 13, 14))


def test_08_composite_three_ways_end_where_the_table_says(notebook_numbers):
    n = chapter(notebook_numbers, "08_reproduction_audit")
    rows = {r["id"]: r for r in n["audit"]}
    ends = n["composite_end"]
    assert ends["exact"][:2] == rows["composite_end_xy"]["exact"]
    assert ends["emulated"][:2] == rows["composite_end_xy"]["emulated"]
    assert all(abs(e[2]) < 1e-9 for e in ends.values())  # every turn is undone
    assert max(abs(a - b) for a, b in zip(ends["sum"], ends["exact"])) > 1e-3  # eq. 11 is off


def test_08_slide_curve_symmetries(notebook_numbers):
    n = chapter(notebook_numbers, "08_reproduction_audit")
    s = n["slide"]
    # the emulation is even in u2 like the published curve; exact is not, but obeys the
    # half-turn symmetry z(-u2) = (R(-theta) z_xy, -theta) of the stance pair
    assert s["emulated_even_xy"] < 1e-9 and s["emulated_odd_theta"] < 1e-9
    assert s["exact_half_turn"] < 1e-9 and s["exact_length_even"] < 1e-9
    assert s["exact_odd_theta"] < 1e-9
    assert s["exact_even_x"] > 0.1  # at u2 = +-1, sampled in every mode
    # the world-frame difference is even because the heading at the window start differs
    # between u2 and -u2 by the subgait's own rotation
    assert s["start_heading"] < 1e-9


def test_08_readings_at_minus_u2_are_farther_than_at_plus_u2(notebook_numbers):
    """The table compares each even-curve reading at +u2; the text gives the gap at -u2."""
    from geogait import audit

    n = chapter(notebook_numbers, "08_reproduction_audit")
    x_pub_1 = {e["id"]: e for e in audit.load_published()}["s13_slide_zx"]["value"][-1]
    # two computations of the exact x at u2 = -1: the slide grid and a call at +-|u2|
    assert abs(n["slide_x_gap_m1"] - abs(n["slide_x_m1_grid"] - x_pub_1)) < 1e-9
    gaps = n["slide_signed_gaps"]
    assert gaps["minus"] > 0.1 > gaps["plus"]
    assert n["slide_x_gap_m1"] == gaps["minus"]  # the worst reading at -u2 is x at u2 = -1


def test_08_unexplained_numbers_are_those_off_by_more_than_the_last_digit(notebook_numbers):
    from geogait import audit

    n = chapter(notebook_numbers, "08_reproduction_audit")
    missed = n["unexplained"]
    assert missed and all(m["gap"] > 0.5 * audit.last_digit(m["published"]) for m in missed)
    assert all(m["gap"] < 0.01 for m in missed)
    assert not any(m["id"] == "composite_end_xy" for m in missed)


# --- end chapter 08 ---


# --- chapters 05-07: issue 10 (the book as a reader meets it) ---
#: MIME types of an output that a reader (or the book) sees as text
TEXT_OUTPUTS = ("text/plain", "text/markdown", "text/html", "text/latex")


def _printed_texts(notebook: Path):
    """Every text a code cell of an executed notebook printed or displayed, with its cell."""
    nb = json.loads(notebook.read_text(encoding="utf-8"))
    for k, cell in enumerate(nb["cells"]):
        for out in cell.get("outputs", []):
            if "text" in out:
                yield k, "".join(out["text"])
            for mime, value in out.get("data", {}).items():
                if mime.startswith("application/papermill.record/"):
                    mime = mime.rsplit("/", 2)[-2] + "/" + mime.rsplit("/", 1)[-1]
                if mime in TEXT_OUTPUTS:
                    yield k, "".join(value) if isinstance(value, list) else str(value)


@pytest.mark.parametrize("name", [n for n in READER_CHECKED if n in NAMES] or _params([]))
def test_no_cell_prints_a_path(notebook_run, name):
    """No output of the chapter shows a path of the build machine (e.g. publish(...)'s
    ``[PosixPath('/.../build/figures/...')]`` as a cell's last expression)."""
    notebook = notebook_run.build / f"{name}.ipynb"
    assert notebook.exists(), f"{name}: no executed notebook in {notebook_run.build}"
    marks = ("PosixPath(", str(layout.ROOT), str(layout.BUILD), str(notebook_run.build), "/tmp/")
    found = [(k, text[:120]) for k, text in _printed_texts(notebook)
             if any(m in text for m in marks)]
    assert not found, f"{name}: cells print paths: {found}"


def test_06_fastest_forward_and_right_are_the_forward_and_right_trots(notebook_numbers):
    """A signed arg-max: the backward and left trots reach the same |z|, so |z| picks a mirror."""
    import geogait as gg

    n = chapter(notebook_numbers, "06_anisotropy")
    assert n["scaling_forward_at"] == [1.0, 1.0]  # conventions C6: the fiducial forward trot
    assert n["scaling_right_at"] == [-1.0, 1.0]  # conventions C6: the right-displacing (+x) trot
    assert n["scaling_forward_max"] > 0.1 and n["scaling_right_max"] > 0.1
    # the mirror images reach the same magnitudes (the old |z| arg-max picked them)
    assert n["scaling_forward_max"] == pytest.approx(n["scaling_y_max"], rel=1e-9)
    assert n["scaling_right_max"] == pytest.approx(n["scaling_x_max"], rel=1e-9)
    fwd = gg.TwoBeatGait("trot", u1=n["scaling_forward_at"]).net_displacement()
    right = gg.TwoBeatGait("trot", u1=n["scaling_right_at"]).net_displacement()
    assert fwd[1] == pytest.approx(n["scaling_forward_max"], abs=1e-9) and abs(fwd[0]) < 1e-9
    assert right[0] == pytest.approx(n["scaling_right_max"], abs=1e-9) and abs(right[1]) < 1e-9


def test_06_speed_control_is_one_run_that_speeds_up_every_five_cycles(notebook_numbers):
    """Fig. 6b: gaits 1, 2, 3 one after the other from the identity, not three shifted paths."""
    import numpy as np

    import geogait as gg
    from geogait.mechanics import se2

    n = chapter(notebook_numbers, "06_anisotropy")
    assert n["speed_run_cycles"] == [5, 5, 5]
    g = np.zeros(3)
    for u, c in zip(n["speed_u1"], n["speed_run_cycles"]):
        g = se2.compose(g, gg.TwoBeatGait("trot", u1=u).net_displacement(c))
    assert np.allclose(n["speed_run_final_pose"], g, atol=1e-9)
    assert abs(n["speed_run_final_pose"][0]) < 1e-9  # one straight course: no sideways offset
    v = n["speed_avg_per_cycle"]
    assert v[0] < v[1] < v[2]


# --- chapter 09: other gaits and other bodies (issue 12) ---


def test_09_corrected_claims_stand_on_their_numbers(notebook_numbers):
    """Chapter 09's wording, pinned: the pace never rotates at any instant (its theta-panel
    is rounding noise along both stance paths); the needed t0/tpi at a limb ratio of 2 lies
    strictly between no scaling and the limb ratio, and nearer 1 at half the stride; the best
    bodies named 'on the edge' sit at an end of the ratio range 2^-1 .. 2."""
    n = chapter(notebook_numbers, "09_gaits_and_bodies")
    assert n["pace_panel_theta_max"] < 1e-12
    assert n["pace_theta_max"] < 1e-12
    assert 1.0 < n["claim_needed_at_2_lo"] < n["claim_needed_at_2_hi"] < 2.0
    assert 0 < n["claim_exponent_half"] < n["claim_exponent"] < 1
    for gait, word in (("trot", "trot"), ("bound", "bound")):
        on = n["best_on_edge"][gait]
        for name, key in (("aspect", "aspect"), ("hind_ratio", "hind")):
            value = n[f"best_{word}_{key}"]
            assert (name in on) == (min(abs(value - 0.5), abs(value - 2.0)) < 1e-12), (gait, name)
    assert n["best_all_on_edge"] == all(len(v) == 3 for v in n["best_on_edge"].values())


def test_09_gait_directions_at_forward_scaling(notebook_numbers):
    n = chapter(notebook_numbers, "09_gaits_and_bodies")
    assert n["trot_forward_y"] == pytest.approx(1.734284, abs=1e-6)  # README / chapter 04
    assert n["bound_forward_y"] > 0.5  # the bound moves forward for u1 = (1, 1) ...
    assert n["pace_forward_y"] < -0.5  # ... the pace backward
    for g in ("trot", "bound", "pace"):  # equal scalings of a symmetric body: straight ahead
        assert abs(n[f"{g}_forward_x"]) < 1e-10 and n[f"{g}_forward_theta_abs"] < 1e-10


def test_09_pace_never_rotates_and_bound_steers_harder(notebook_numbers):
    n = chapter(notebook_numbers, "09_gaits_and_bodies")
    assert n["pace_theta_max"] < 1e-12
    assert n["pace_scaling_max_abs_x"] < 1e-12  # no sideways motion without slides
    assert n["pace_sliding_max_abs_x"] > 0.1  # the slides move it sideways
    for g in ("trot", "bound"):  # the scaling square never turns, the sliding square does
        assert n[f"{g}_scaling_max_abs_theta"] < 1e-10
        assert n[f"{g}_sliding_max_abs_theta"] > 0.1
    assert n["fid_bound_steering"] > n["fid_trot_steering"]
    assert abs(n["fid_pace_steering"]) < 1e-12 and n["fid_pace_turning_radius_abs"] is None


def test_09_reference_shapes_mirror_each_other(notebook_numbers):
    n = chapter(notebook_numbers, "09_gaits_and_bodies")
    for g in ("trot", "bound", "pace"):
        a, b = n["alpha_star"][g]  # the two pairs of a symmetric body: alpha*_b = -alpha*_a
        assert a == pytest.approx([-v for v in b], abs=1e-9)


def test_09_metrics_bound_the_sampled_fields(notebook_numbers):
    n = chapter(notebook_numbers, "09_gaits_and_bodies")
    for g in ("trot", "bound", "pace"):  # an optimum over the square >= any sample of it
        assert n[f"fid_{g}_forward"] >= n[f"{g}_scaling_max_abs_y"] - 1e-9
        assert n[f"fid_{g}_sideways"] >= n[f"{g}_scaling_max_abs_x"] - 1e-9
        assert n[f"fid_{g}_forward"] == pytest.approx(n[f"fid_{g}_backward"], rel=1e-9)
    assert n["fid_trot_steering"] >= n["trot_sliding_max_abs_theta"] - 1e-9
    assert n["fid_bound_steering"] >= n["bound_sliding_max_abs_theta"] - 1e-9
    assert n["fid_trot_forward"] == pytest.approx(n["trot_forward_y"], abs=1e-9)
    s07 = chapter(notebook_numbers, "07_steering")
    assert n["fid_trot_steering"] >= s07["forward_theta_max_anti"] - 1e-9
    a06 = chapter(notebook_numbers, "06_anisotropy")
    assert n["fid_trot_anisotropy_07"] == pytest.approx(a06["anisotropy_ratio"][2], rel=0.05)


def test_09_sweep_ran_and_the_hind_limb_claim_fails(notebook_numbers):
    n = chapter(notebook_numbers, "09_gaits_and_bodies")
    grid = n["sweep_grid"]
    cells = len(grid["aspect"]) * len(grid["hind_ratio"]) * len(grid["hip_angle"])
    assert n["sweep_cells"] == cells * len(grid["gaits"])
    assert n["sweep_failed"] < n["sweep_cells"] / 2
    # equal legs on a body symmetric front to back: time reversal needs t0 = tpi exactly
    assert n["claim_equal_legs_max_dev"] < 1e-9
    # the claim needed = limb ratio fails: the needed ratio moves the right way, much less
    assert n["claim_verdict"] == "does not hold" and n["claim_max_rel_dev"] > 0.1
    assert 0 < n["claim_exponent"] < 0.8
    assert n["claim_theta_claim_max"] > 1e-3
    for row in n["claim_by_hind_ratio"]:
        h, lo, hi = row["hind_ratio"], row["needed_min"], row["needed_max"]
        if h > 1:
            assert 1 < lo <= hi < h
        elif h < 1:
            assert h < lo <= hi < 1


# --- chapter 10 ---
def _wrapped(d):
    import numpy as np

    d = np.array(d, float)
    d[..., 2] = (d[..., 2] + np.pi) % (2 * np.pi) - np.pi
    return d


def test_10_small_strides_turn_ever_tighter(notebook_numbers):
    """u = (a, -a, 2a, 2a): the turn grows like a^2 and the step like a^3, so r -> 0."""
    import math

    n = chapter(notebook_numbers, "10_planning")
    big, small = (n["small_turns"][k] for k in ("0.1", "0.03"))
    for t in (big, small):  # paper eq. 16 from the displacement itself
        x, y, th = t["z"]
        assert math.isclose(t["radius"], math.hypot(x, y) / (2 * math.sin(th / 2)), rel_tol=1e-9)
    ratio = 0.1 / 0.03
    assert math.log(big["z"][2] / small["z"][2], ratio) == pytest.approx(2, abs=0.05)
    assert math.log(math.hypot(*big["z"][:2]) / math.hypot(*small["z"][:2]), ratio) == \
        pytest.approx(3, abs=0.05)
    assert small["radius"] < big["radius"] < 0.2
    assert n["small_turn_radius_2"] == small["radius"]
    import numpy as np

    curve = n["radius_against_amplitude"]  # the figure: r falls with a, about like a itself
    amp, rad = np.asarray(curve["a"]), np.asarray(curve["radius"])
    assert np.all(np.diff(rad) > 0)
    small_a = amp < 0.05
    slope = np.polyfit(np.log(amp[small_a]), np.log(rad[small_a]), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.05)


def test_10_default_schedule_is_small_and_accurate(notebook_numbers):
    import geogait as gg

    n = chapter(notebook_numbers, "10_planning")
    res = n["default_resolution"]
    assert n["default_bytes"] == 2 * res * res * 3 * 4  # two tables of (x, y, theta), float32
    assert n["default_error_max"] < 1e-4
    # the lookup of the forward trot against the ODE baseline (not the evaluator the tables used)
    y_ode = gg.TwoBeatGait("trot").net_displacement(method="ode")[1]
    assert abs(n["default_lookup_forward"] - y_ode) < 1e-4
    assert n["loaded_equal"] is True and n["damaged_error"] == "DataFileError"
    assert n["file_bytes"] > n["default_bytes"]  # the tables plus their metadata


def test_10_schedule_error_shrinks_with_resolution_and_float32_halves_the_size(notebook_numbers):
    n = chapter(notebook_numbers, "10_planning")
    rows = n["error_rows"]
    for deg in (3, 5):
        for dtype in ("float32", "float64"):
            errs = [r["max"] for r in sorted(rows, key=lambda r: r["resolution"])
                    if r["degree"] == deg and r["dtype"] == dtype]
            assert len(errs) >= 2 and all(a > b for a, b in zip(errs, errs[1:]))
    by = {(r["resolution"], r["degree"], r["dtype"]): r for r in rows}
    for (res, deg, dtype), r in by.items():
        assert r["bytes"] == 2 * res * res * 3 * (4 if dtype == "float32" else 8)
        if deg == 3:
            assert by[(res, 5, dtype)]["max"] < r["max"]  # quintic beats bicubic
    assert 3.0 < n["bicubic_order"] < 5.0  # a cubic spline's error falls as h**4


def test_10_reachable_extent_is_symmetric_and_exact(notebook_numbers):
    import numpy as np

    import geogait as gg

    n = chapter(notebook_numbers, "10_planning")
    for a, b in (("forward", "backward"), ("right", "left"), ("turn_left", "turn_right")):
        assert n[f"extent_{a}_any"] == pytest.approx(-n[f"extent_{b}_any"], abs=1e-9)
    for key in ("forward", "backward", "right", "left"):
        assert abs(n[f"extent_{key}_pure"]) <= abs(n[f"extent_{key}_any"]) + 1e-12
        for kind in ("any", "pure"):  # each extreme is what its inputs give
            u = n[f"extent_{key}_{kind}_u"]
            z = gg.TwoBeatGait("trot", u1=tuple(u[:2]), u2=tuple(u[2:])).net_displacement()
            assert np.abs(_wrapped(z - np.array(n[f"extent_{key}_{kind}_z"]))).max() < 1e-10
    # straight ahead is the fiducial forward trot (ODE baseline), and no turn on the spot
    y_ode = gg.TwoBeatGait("trot").net_displacement(method="ode")[1]
    assert n["extent_forward_pure"] == pytest.approx(y_ode, abs=1e-9)
    assert abs(n["extent_turn_left_pure"]) < 1e-9 and abs(n["extent_turn_right_pure"]) < 1e-9
    lo, hi = np.array(n["reach_bounds"]).T  # the optimised extremes bound the exact samples
    assert n["extent_right_any"] >= hi[0] - 1e-12 and n["extent_forward_any"] >= hi[1] - 1e-12
    assert n["extent_turn_left_any"] >= hi[2] - 1e-12
    assert n["extent_forward_any"] > n["extent_forward_pure"]  # the fastest cycle turns a little
    # the sharpest turn's radius, by paper eq. 16 through the gait's own method
    u = n["extent_turn_left_any_u"]
    r = gg.TwoBeatGait("trot", u1=tuple(u[:2]), u2=tuple(u[2:])).turning_radius()
    assert n["sharpest_turn_radius"] == pytest.approx(r, rel=1e-9)
    counts = n["slice_counts"]
    assert all(a >= b for a, b in zip(counts, counts[1:])) and counts[-1] > 0


def test_10_inverse_design_is_exact_and_least_effort_on_its_family(notebook_numbers):
    import numpy as np

    import geogait as gg

    n = chapter(notebook_numbers, "10_planning")
    u = n["design_u"]
    z = gg.TwoBeatGait("trot", u1=tuple(u[:2]), u2=tuple(u[2:])).net_displacement()
    assert np.abs(_wrapped(z - np.array(n["design_target"]))).max() < 1e-10
    assert n["design_effort"] == pytest.approx(float(np.dot(u, u)), abs=1e-14)
    assert n["family_points"] > 20 and n["family_residual_max"] < 1e-10
    assert n["family_effort_min"] >= n["design_effort"] - 1e-12
    assert n["family_effort_max"] > n["design_effort"]
    assert n["inverse_all_reached"] is True and n["inverse_residual_max"] < 1e-10
    assert n["inverse_more_effort"] <= max(1, n["n_targets"] // 50)  # a local minimum, rarely
    assert 0 < n["schedule_inverse_miss_max"] < 1e-4  # the schedule's own error, no more


def test_10_unreachable_target_reports_a_reachable_nearest_point(notebook_numbers):
    import numpy as np

    n = chapter(notebook_numbers, "10_planning")
    near = np.array(n["unreachable_nearest"])
    d = np.linalg.norm(_wrapped(near - [0.0, 3.0, 0.0]))
    assert n["unreachable_distance"] == pytest.approx(d, abs=1e-9)
    # nothing reachable has y above the forward extreme, so the distance is at least this
    assert n["unreachable_distance"] >= 3.0 - n["extent_forward_any"] - 1e-9
    assert near[1] <= n["extent_forward_any"] + 1e-9


def test_10_executed_runs_are_the_slipped_exact_gaits(notebook_numbers):
    import numpy as np

    import geogait as gg

    n = chapter(notebook_numbers, "10_planning")
    f, e = np.array(n["loop_slip_scale"]), np.array(n["loop_slip_heading"])
    assert np.all((0.9 <= f) & (f <= 1.1)) and np.all(np.abs(e) <= 0.02)
    for loop in ("closed", "open"):
        u = np.array(n[f"loop_{loop}_u"])
        z = gg.cycle_displacement("trot", *u.T)
        slipped = np.c_[f[:, None] * z[:, :2], f * z[:, 2] + e]
        assert np.allclose(n[f"loop_{loop}_z_executed"], slipped, atol=1e-12)
        g, poses = np.zeros(3), np.array(n[f"loop_{loop}_poses"])
        for k, zk in enumerate(slipped):
            g = gg.se2.compose(g, zk)
            assert np.abs(_wrapped(g - poses[k + 1])).max() < 1e-9
    assert np.allclose(n["loop_reference"][0], 0.0)
    assert n["loop_closed_u"][0] == n["loop_open_u"][0]  # both plan cycle 1 from the start


def test_10_closed_loop_stays_on_the_path_while_open_loop_drifts(notebook_numbers):
    import numpy as np

    n = chapter(notebook_numbers, "10_planning")
    for name in ("circle", "figure8", "lane_change", "parallel_park"):
        assert n[f"{name}_cross_track_max"] < 0.1 and n[f"{name}_heading_max"] < 0.05
    closed = np.abs(n["loop_closed_cross_track"])
    opened = np.abs(n["loop_open_cross_track"])
    assert len(closed) == len(opened) == n["figure8_cycles"] + 1
    assert closed.max() < 0.1 and opened.max() > 10 * closed.max()
    assert n["seeds_closed_worst"] < n["seeds_open_best"]
    assert len(n["seeds_closed_cross_track_max"]) == n["n_seeds"]
    assert n["deterministic"] is True


def test_10_figures_animation_and_recording(notebook_run, notebook_numbers):
    n = chapter(notebook_numbers, "10_planning")
    assert {"10_schedule_tables", "10_schedule_errors", "10_reachable_slices",
            "10_reachable_projections", "10_solution_family", "10_inverse_accuracy",
            "10_named_paths", "10_figure8_loops", "10_figure8_errors"} <= set(n["figures"])
    assert n["animations"] == ["10_figure8_closed_loop"]
    video = notebook_run.build / "animations" / "10_figure8_closed_loop.mp4"
    assert video.stat().st_size > 1000 and video.read_bytes()[4:8] == b"ftyp"
    frames = (n["anim_last_cycle"] - n["anim_first_cycle"] + 1) * 12 + 1
    assert n["anim_frames"] == frames  # 12 frames per gait cycle
    from geogait.output import recording

    info = recording.check_recording(notebook_run.build / "recordings" / "figure8_closed_loop.rrd")
    assert "/world/reference/path" in info["entities"]


# --- end chapter 10 ---
