"""The published readings (``data/published_values.json``) beside the emulated and exact values.

>>> [e["id"] for e in load_published()][:2]
['s13_slide_zx', 's13_slide_zy']
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from geogait.audit.emulation import (
    emulated_sliding_displacement,
    emulated_subgait,
    library_inputs,
    reference_shape,
)
from geogait.audit.runs import speed_control_run, steering_composite_run
from geogait.errors import DataFileError
from geogait.gaits import DATA_DIR
from geogait.gaits import stance_ends, subgait_displacement
from geogait.mechanics.systems import rigid_quadruped

__all__ = ["AGREEMENT", "PUBLISHED_PATH", "PROVENANCE_KEYS", "EVALUATORS", "load_published",
           "last_digit", "verdict", "audit_entries"]

#: Agreement asked of the emulation (issue 9): within 0.01 of each reading.
AGREEMENT = 0.01
#: ``<repo>/data/published_values.json``, the published readings with their provenance.
#:
#: :meta hide-value:
PUBLISHED_PATH = DATA_DIR / "published_values.json"
#: Optional provenance keys of a published reading (strings when present; the project's own
#: file gives all three for every entry).
PROVENANCE_KEYS = ("paper_figure", "script_figure", "how_read")


def load_published(path=None) -> list:
    """The entries of ``published_values.json`` (default :data:`PUBLISHED_PATH`), validated.

    Each entry has an ``id`` (str), ``what`` and ``source`` (str), a ``value`` (a number or
    a list of numbers) and, optionally, ``u2``: a list as long as ``value``, and the
    provenance strings of :data:`PROVENANCE_KEYS` (the paper's panel, the live script's
    figure, and what was read off it).

    Raises
    ------
    DataFileError
        Missing file, not JSON, no ``values`` list, or a malformed entry.

    """
    path = Path(PUBLISHED_PATH if path is None else path)
    try:
        doc = json.loads(path.read_text())
    except FileNotFoundError as e:
        raise DataFileError(
            f"the published values file {path} does not exist; pass the path of a readings "
            "file laid out like the repository's data/published_values.json"
        ) from e
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise DataFileError(f"the published values file {path} is not readable JSON ({e}); "
                            "restore it") from e
    vals = doc.get("values") if isinstance(doc, dict) else None
    if not isinstance(vals, list) or not vals:
        raise DataFileError(f"{path} has no non-empty list under the key 'values'; restore it")

    def num(v):
        return isinstance(v, (int, float)) and not isinstance(v, bool)

    seen = set()
    for e in vals:
        ok = (isinstance(e, dict) and isinstance(e.get("id"), str)
              and all(isinstance(e.get(k), str) for k in ("what", "source"))
              and all(isinstance(e.get(k, ""), str) for k in PROVENANCE_KEYS))
        v = e.get("value") if ok else None
        ok = ok and (num(v) or (isinstance(v, list) and v and all(num(x) for x in v)))
        if ok and "u2" in e:
            u = e["u2"]
            ok = (isinstance(u, list) and isinstance(v, list) and len(u) == len(v)
                  and all(num(x) for x in u))
        if not ok or e["id"] in seen:
            raise DataFileError(
                f"entry {e!r} of {path} is malformed (or its id repeats): each entry needs a "
                "unique string id, strings what and source, a number or a non-empty list of "
                "numbers as value, optionally u2, a list of numbers as long as value, and "
                "optionally the strings " + ", ".join(PROVENANCE_KEYS)
            )
        seen.add(e["id"])
    return vals


def last_digit(value):
    """Unit of the last digit of a reading (``10^-decimals``), shaped like ``value``.

    Read from the shortest decimal form of the float, so trailing zeros of the file's text
    (``1.10``) are not seen: write readings without them.

    >>> last_digit([1.114, 5.41, 12.287])
    [0.001, 0.01, 0.001]
    >>> last_digit(0.0422)
    0.0001
    """
    def unit(x):
        s = repr(float(x))
        if "e" in s or "E" in s:
            mant, ex = s.lower().split("e")
            dec = len(mant.split(".")[1]) if "." in mant else 0
            return 10.0 ** (int(ex) - dec)
        dec = len(s.split(".")[1].rstrip("0")) if "." in s else 0
        return 10.0 ** -dec
    return [unit(x) for x in value] if isinstance(value, list) else unit(value)


def _gap(a, b, unit):
    """Largest absolute gap and largest gap in units of the last digit."""
    a, b, u = (np.atleast_1d(np.asarray(x, float)) for x in (a, b, unit))
    d = np.abs(a - b)
    return float(d.max()), float((d / u).max())


def verdict(published, emulated, emulated_default_tol, exact) -> str:
    """A one-line verdict on one reading, computed from the four numbers.

    A value *matches to the last digit* when every component lies within half a unit of
    the reading's last digit (the reading is the value rounded); otherwise "within 0.01" is
    the agreement issue 9 asks of the emulation (:data:`AGREEMENT`).  The cases, in order:
    both exact and emulated match; the bookkeeping leaves the number unchanged (emulated
    equals exact to 1e-9); the emulation matches; only the ode45-tolerance emulation
    matches; exact is at least as close as the emulation; the emulation is within
    :data:`AGREEMENT`; it is not.

    Parameters
    ----------
    published, emulated, emulated_default_tol, exact : float or list of float

    Returns
    -------
    str

    Examples
    --------
    >>> v = verdict([19.74, 15.25], [19.7416, 15.2467], [19.7416, 15.2467], [19.15, 16.88])
    >>> print(v.replace(": ", ":\\n"))
    bookkeeping explains it:
    the emulation matches the reading to its last digit (exact is 1.6 away)
    >>> print(verdict(0.3328, 0.3322, 0.3322, 0.2443).replace(": ", ":\\n"))
    bookkeeping explains most of it:
    the emulation is 0.0006 from the reading (6 units of its last digit), exact 0.088
    >>> verdict(1.11, 1.1105, 1.1104, 1.1105)
    'nothing to explain: exact and emulated both match the reading to its last digit'
    """
    unit = last_digit(published)
    dm, nm = _gap(emulated, published, unit)
    _, no = _gap(emulated_default_tol, published, unit)
    dx, nx = _gap(exact, published, unit)
    same = _gap(emulated, exact, 1.0)[0] <= 1e-9
    if nm <= 0.5 and nx <= 0.5:
        return "nothing to explain: exact and emulated both match the reading to its last digit"
    if same:
        return (f"the bookkeeping does not change it (emulated = exact): both are {dm:.2g} from "
                f"the reading ({nm:.0f} units of its last digit)")
    if nm <= 0.5:
        return ("bookkeeping explains it: the emulation matches the reading to its last digit "
                f"(exact is {dx:.2g} away)")
    if no <= 0.5:
        return ("bookkeeping and default tolerances explain it: the emulation at ode45 "
                f"tolerances matches the reading to its last digit (at exact integration it is "
                f"{dm:.2g} away, exact {dx:.2g})")
    if dm >= dx:
        return (f"not explained by the bookkeeping: exact is as close or closer ({dx:.2g}) than "
                f"the emulation ({dm:.2g})")
    if dm <= AGREEMENT:
        return (f"bookkeeping explains most of it: the emulation is {dm:.1g} from the reading "
                f"({nm:.0f} units of its last digit), exact {dx:.2g}")
    return (f"not explained: the emulation misses the reading by {dm:.2g} (exact by {dx:.2g}), "
            f"more than {AGREEMENT:g}")


def _slide_component(pair, d, k):
    """Component ``k`` of a pair's sliding subgait at the entry's ``u2`` (authors' input)."""
    def emulated(entry, tol):
        st = rigid_quadruped().stance(*pair)
        return emulated_sliding_displacement(st, entry["u2"], d, tol=tol)[:, k]

    def exact(entry):
        st = rigid_quadruped().stance(*pair)
        u1, u2 = library_inputs("sliding", entry["u2"], d)
        return subgait_displacement(st, reference_shape(st), u1, u2)[:, k]

    return emulated, exact


def _slide_start(pair, d, u2=1.0):
    """Stance start shape of a pair's sliding subgait at ``u2`` (authors' input)."""
    def emulated(entry, tol):
        st = rigid_quadruped().stance(*pair)
        return emulated_subgait(st, "sliding", u2, d, tol=tol).alpha_start

    def exact(entry):
        st = rigid_quadruped().stance(*pair)
        u1, lu2 = library_inputs("sliding", u2, d)
        return stance_ends(st, reference_shape(st), u1, lu2)[0]

    return emulated, exact


#: How each published id is computed: ``id -> (emulated(entry, tol), exact(entry))``.
EVALUATORS = {
    "s13_slide_zx": _slide_component((1, 3), +1, 0),
    "s13_slide_zy": _slide_component((1, 3), +1, 1),
    "s13_slide_ztheta": _slide_component((1, 3), +1, 2),
    "s13_slide_alpha_start": _slide_start((1, 3), +1),
    "s24_slide_alpha_start": _slide_start((2, 4), -1),
    "composite_end_xy": (
        lambda entry, tol: steering_composite_run("emulated", tol).end[:2],
        lambda entry: steering_composite_run("exact").end[:2],
    ),
    "speed_boxes_y": (
        lambda entry, tol: speed_control_run("emulated", tol).gait_end[:, 1],
        lambda entry: speed_control_run("exact").gait_end[:, 1],
    ),
}


def _like(value, x):
    """``x`` as plain floats, shaped like the entry's ``value`` (a float or a list)."""
    x = np.asarray(x, float)
    if isinstance(value, list):
        if x.shape != (len(value),):
            raise DataFileError(f"an evaluator returned shape {x.shape} for a reading of "
                                f"{len(value)} numbers")
        return [float(v) for v in x]
    return float(x.reshape(-1)[0])


def audit_entries(path=None) -> list:
    """Every published reading beside the emulated, ode45-tolerance and exact values.

    Parameters
    ----------
    path : str or Path, optional
        ``published_values.json`` (default :data:`PUBLISHED_PATH`).

    Returns
    -------
    list of dict
        One per entry, in file order, with keys ``id``, ``what``, ``source``,
        ``published``, ``emulated``, ``emulated_default_tol``, ``exact`` (each shaped like
        the entry's ``value``: a float or a list of floats), ``emulated_minus_published``,
        ``emulated_default_tol_minus_published``, ``exact_minus_published``,
        ``last_digit`` and ``verdict`` (one line, from the numbers).  An id without an
        evaluator in :data:`EVALUATORS` gets None values and the verdict ``"not audited"``.

    Raises
    ------
    DataFileError
        If the file is missing or malformed.

    Examples
    --------
    >>> rows = {r["id"]: r for r in audit_entries()}
    >>> print(rows["composite_end_xy"]["verdict"].replace(": ", ":\\n"))
    bookkeeping explains it:
    the emulation matches the reading to its last digit (exact is 1.6 away)
    """
    out = []
    for e in load_published(path):
        pub = e["value"]
        row = {"id": e["id"], "what": e["what"], "source": e["source"], "published": pub}
        fns = EVALUATORS.get(e["id"])
        if fns is None:
            row.update({k: None for k in ("emulated", "emulated_default_tol", "exact",
                                          "emulated_minus_published",
                                          "emulated_default_tol_minus_published",
                                          "exact_minus_published")})
            row.update(last_digit=last_digit(pub),
                       verdict="not audited: no evaluator for this id in geogait.audit.published")
            out.append(row)
            continue
        em_fn, ex_fn = fns
        em, em45, ex = (_like(pub, em_fn(e, "exact")), _like(pub, em_fn(e, "ode45")),
                        _like(pub, ex_fn(e)))

        def diff(a, pub=pub):
            return _like(pub, np.asarray(a) - np.asarray(pub))

        row.update(emulated=em, emulated_default_tol=em45, exact=ex,
                   emulated_minus_published=diff(em),
                   emulated_default_tol_minus_published=diff(em45),
                   exact_minus_published=diff(ex), last_digit=last_digit(pub),
                   verdict=verdict(pub, em, em45, ex))
        out.append(row)
    return out
