"""The reproduction audit's tables (chapter 08), laid out from :mod:`geogait.audit.emulation`.

:func:`audit_table` (a reStructuredText :func:`grid_table`: a reading spans a row),
:func:`gait_comparison_table`, :func:`unexplained` / :func:`unexplained_list` and
:func:`slide_readings`.

>>> print(grid_table(["a", "b"], [["1", "2"]]).splitlines()[1])
| a | b |
"""

from __future__ import annotations

import re

import numpy as np


__all__ = ["AUDIT_QUANTITIES", "grid_table", "audit_table", "gait_comparison_table",
           "slide_readings", "unexplained", "unexplained_list"]


def _u2_rows(e):
    return [f"$u_2 = {u:g}$" for u in e["u2"]]


#: How the audit table names each published reading:
#: ``id -> (paper panel, quantity, labels(entry))``, ``labels`` giving one label per number of
#: the entry's ``value`` (Markdown, ``$...$`` for math).
AUDIT_QUANTITIES = {
    "s13_slide_zx": ("5", "S13 $z^x$ against $u_2$", _u2_rows),
    "s13_slide_zy": ("5", "S13 $z^y$ against $u_2$", _u2_rows),
    "s13_slide_ztheta": ("5", r"S13 $z^\theta$ against $u_2$", _u2_rows),
    "s13_slide_alpha_start": ("5", "S13 stance start shape at $u_2 = 1$",
                              lambda e: [r"$\alpha_1$", r"$\alpha_3$"]),
    "s24_slide_alpha_start": ("5", "S24 stance start shape at $u_2 = 1$",
                              lambda e: [r"$\alpha_2$", r"$\alpha_4$"]),
    "composite_end_xy": ("6f", "steering composite, end position", lambda e: ["$x$", "$y$"]),
    "speed_boxes_y": ("6b", "speed-control run, body $y$ after each gait",
                      lambda e: [f"gait {k}" for k in range(1, len(e["value"]) + 1)]),
}


def _listed(v):
    return list(v) if isinstance(v, (list, tuple)) else [v]


def _decimals(x) -> int:
    from geogait.audit import last_digit

    return max(0, int(round(-np.log10(last_digit(float(x))))))


def _num(v, dp: int, sign: bool = False) -> str:
    """``v`` to ``dp`` decimals, rounding noise printed as 0, minus signs as U+2212."""
    if v is None:
        return "-"
    v = float(v)
    v = 0.0 if abs(v) < 0.5 * 10.0 ** -dp else v
    return f"{v:{'+' if sign else ''}.{dp}f}".replace("-", "\u2212")


def _script_figure(source: str) -> str:
    """``"steerable live script, figure 6"`` -> ``"script fig. 6"``."""
    words = source.replace(",", " ").split()
    return f"script fig. {words[-1]}" if len(words) > 1 and words[-2] == "figure" else source


def _quantity(r, e):
    """``(panel, quantity, labels)`` of an audit row (fallbacks for an unknown id)."""
    panel, title, names = AUDIT_QUANTITIES.get(r["id"], (None, r["id"], None))
    n = len(_listed(e["value"]))
    return panel, title, (names(e) if names else [f"[{k}]" for k in range(n)])


def _rst(text: str) -> str:
    """Markdown ``$math$`` as reStructuredText ``:math:`` roles."""
    return re.sub(r"\$([^$]+)\$", r":math:`\1`", text)


def grid_table(header, rows) -> str:
    """A reStructuredText grid table; a row given as a string spans all columns.

    Column widths follow the longest cell (header cells wrap at spaces to fit); spanning
    rows wrap to the table's width.  For tables whose rows need a line across all columns
    (a Markdown pipe table cannot span).

    >>> print(grid_table(["a", "b b"], [["1", "2"], "all of it"]))
    +---+---+
    | a | b |
    |   | b |
    +===+===+
    | 1 | 2 |
    +---+---+
    | all   |
    | of it |
    +---+---+
    """
    import textwrap

    ncol = len(header)
    cells = [r for r in rows if not isinstance(r, str)]
    width = [max([max((len(w) for w in header[k].split()), default=1)]
                 + [len(r[k]) for r in cells]) for k in range(ncol)]
    total = sum(width) + 3 * (ncol - 1)

    def line(ch="-"):
        return "+" + "+".join(ch * (w + 2) for w in width) + "+"

    def row(texts):
        cols = [textwrap.wrap(t, w) or [""] for t, w in zip(texts, width)]
        return [("| " + " | ".join(c[i].ljust(w) if i < len(c) else " " * w
                                   for c, w in zip(cols, width)) + " |")
                for i in range(max(len(c) for c in cols))]

    out = [line(), *row(header), line("=")]
    for r in rows:
        if isinstance(r, str):
            out += [f"| {t.ljust(total)} |" for t in textwrap.wrap(r, total)]
        else:
            out += row(r)
        out.append(line())
    return "\n".join(out)


#: Column heads of :func:`audit_table`.
AUDIT_HEADER = ("", "reading", "emulated", "emulated, ode45 tol.", "exact",
                "exact − reading", "emulated − reading")


def audit_table(rows, published) -> str:
    """The reproduction audit as a table (MyST text holding a reStructuredText grid table).

    Every published reading is a block of rows: a line naming the quantity and the figure
    (the paper's panel and the live script's figure the reading was taken from); one row
    per number with its label, the published reading, the emulated value (the authors'
    bookkeeping, exact integration), the same at ode45's default tolerances, the exact
    value, exact minus the reading and emulated minus the reading; and a line with the
    verdict.  Values carry one decimal more than the reading.

    Parameters
    ----------
    rows : list of dict
        :func:`geogait.audit.published.audit_entries`.
    published : list of dict
        :func:`geogait.audit.published.load_published` (for ``u2`` and the labels).

    Returns
    -------
    str
        An ``{eval-rst}`` block, for ``glue(key, Markdown(...))`` and ``{glue:md}``.

    Examples
    --------
    >>> from geogait import audit
    >>> row = {"id": "composite_end_xy", "source": "steerable live script, figure 6",
    ...        "published": [19.74, 15.25], "emulated": [19.7416, 15.2467],
    ...        "emulated_default_tol": [19.7416, 15.2467], "exact": [19.15, 16.8802],
    ...        "exact_minus_published": [-0.59, 1.6302],
    ...        "emulated_minus_published": [0.0016, -0.0033], "verdict": "explained"}
    >>> print("\\n".join(audit_table([row], audit.load_published()).splitlines()[6:13]))
    | steering composite, end position (paper Fig. 6f, script fig. 6)          |
    +-----------+---------+----------+-----------+--------+---------+----------+
    | :math:`x` | 19.74   | 19.742   | 19.742    | 19.150 | −0.590  | +0.002   |
    +-----------+---------+----------+-----------+--------+---------+----------+
    | :math:`y` | 15.25   | 15.247   | 15.247    | 16.880 | +1.630  | −0.003   |
    +-----------+---------+----------+-----------+--------+---------+----------+
    | *Verdict:* explained.                                                    |
    """
    entries = {e["id"]: e for e in published}
    body = []
    for r in rows:
        e = entries.get(r["id"], {"value": r["published"]})
        panel, title, labels = _quantity(r, e)
        where = f"paper Fig. {panel}, " if panel else ""
        body.append(f"{_rst(title)} ({where}{_script_figure(r['source'])})")
        pub = _listed(r["published"])
        cols = [[None] * len(pub) if r[k] is None else _listed(r[k]) for k in
                ("emulated", "emulated_default_tol", "exact", "exact_minus_published",
                 "emulated_minus_published")]
        for k, (label, p) in enumerate(zip(labels, pub)):
            dp = _decimals(p) + 1  # values, signed differences (the last two columns)
            body.append([_rst(label), repr(float(p)).replace("-", "\u2212")]
                        + [_num(c[k], dp, sign=j >= 3) for j, c in enumerate(cols)])
        body.append(f"*Verdict:* {r['verdict']}.")
    return "```{eval-rst}\n" + grid_table(list(AUDIT_HEADER), body) + "\n```"


def unexplained(rows, published) -> list:
    """The published numbers the emulation does not reproduce to their last digit.

    A number is reproduced when the emulated value lies within half a unit of the reading's
    last digit (:func:`geogait.audit.published.last_digit`), as in :func:`geogait.audit.published.verdict`.

    Parameters
    ----------
    rows : list of dict
        :func:`geogait.audit.published.audit_entries`.
    published : list of dict
        :func:`geogait.audit.published.load_published`.

    Returns
    -------
    list of dict
        One per such number, in table order: ``id``, ``quantity`` (the table's label),
        ``published``, ``emulated``, ``exact``, ``gap`` (``|emulated - published|``),
        ``units`` (the gap in units of the reading's last digit) and ``emulated_is_exact``
        (the bookkeeping leaves this number unchanged, to 1e-9).

    Examples
    --------
    >>> rows = [{"id": "speed_boxes_y", "published": [1.114, 5.41], "emulated": [1.1193, 5.4117],
    ...          "exact": [1.1284, 5.4645]}]
    >>> [(u["quantity"], round(u["gap"], 4)) for u in unexplained(rows, [])]
    [('speed-control run, body $y$ after each gait (gait 1)', 0.0053)]
    """
    from geogait.audit import last_digit

    entries = {e["id"]: e for e in published}
    out = []
    for r in rows:
        if r.get("emulated") is None:
            continue
        e = entries.get(r["id"], {"value": r["published"]})
        _, title, labels = _quantity(r, e)
        for name, p, m, x in zip([f"{title} ({lab})" for lab in labels], _listed(r["published"]),
                                 _listed(r["emulated"]), _listed(r["exact"])):
            gap = abs(m - p)
            units = gap / last_digit(p)
            if units > 0.5:
                out.append({"id": r["id"], "quantity": name, "published": p, "emulated": m,
                            "exact": x, "gap": gap, "units": units,
                            "emulated_is_exact": abs(m - x) <= 1e-9})
    return out


def unexplained_list(items) -> str:
    """:func:`unexplained` as a Markdown bullet list, one line per number.

    >>> print(unexplained_list([{"quantity": "$y$ after gait 1", "published": 1.114,
    ...                          "emulated": 1.11929, "exact": 1.12836, "gap": 0.00529,
    ...                          "units": 5.29, "emulated_is_exact": False}]))
    ... # doctest: +NORMALIZE_WHITESPACE
    - $y$ after gait 1: published 1.114, emulated 1.1193, off by 0.0053
      (5.3 units of the last digit); exact 1.1284
    """
    lines = []
    for u in items:
        dp = _decimals(u["published"]) + 1
        same = ("; emulated = exact here, the bookkeeping does not change it"
                if u["emulated_is_exact"] else f"; exact {_num(u['exact'], dp)}")
        lines.append(f"- {u['quantity']}: published {_num(u['published'], dp - 1)}, emulated "
                     f"{_num(u['emulated'], dp)}, off by {u['gap']:.2g} ({u['units']:.2g} units "
                     f"of the last digit){same}")
    return "\n".join(lines)


def gait_comparison_table(rows) -> str:
    """Exact beside emulated per-cycle displacement and turning radius, as a Markdown table.

    Three rows per labelled gait: the exact ``(x, y, theta)`` per cycle and turning radius
    (paper eq. 16; ``∞`` for a gait that does not turn), the emulated ones, and their difference
    (emulated minus exact); the gait's label and inputs ``u1``, ``u2`` head its first two
    rows.

    Parameters
    ----------
    rows : list of dict
        :func:`geogait.audit.runs.labelled_gait_comparison`.

    Returns
    -------
    str

    Examples
    --------
    >>> row = {"label": 5, "u1": [1.0, 1.0], "u2": [-0.5, 0.5], "exact": [0.1627, 1.6421, -0.1975],
    ...        "emulated": [0.0781, 1.5802, -0.1975], "difference": [-0.0846, -0.0619, 0.0],
    ...        "radius_exact": -8.3678, "radius_emulated": -8.0230, "radius_difference": 0.3448}
    >>> print(gait_comparison_table([row]))
    | gait | inputs | | $x$ | $y$ | $\\theta$ | $r$ |
    |---|---|---|---|---|---|---|
    | **5** | $u_1 = (1, 1)$ | exact | +0.163 | +1.642 | −0.198 | −8.368 |
    | | $u_2 = (-0.5, 0.5)$ | emulated | +0.078 | +1.580 | −0.198 | −8.023 |
    | | | difference | −0.085 | −0.062 | +0.000 | +0.345 |
    """
    head = ("| gait | inputs | | $x$ | $y$ | $\\theta$ | $r$ |\n"
            "|---|---|---|---|---|---|---|\n")

    def radius(v, sign=False):
        return "∞" if np.isinf(v) else _num(v, 3, sign)

    def pair(u):
        return "({:g}, {:g})".format(*u)

    lines = []
    for r in rows:
        d_r = "-" if np.isinf(r["radius_exact"]) else radius(r["radius_difference"], True)
        for first, second, which, z, rad in (
                (f"**{r['label']}**", f"$u_1 = {pair(r['u1'])}$", "exact", r["exact"],
                 radius(r["radius_exact"], True)),
                ("", f"$u_2 = {pair(r['u2'])}$", "emulated", r["emulated"],
                 radius(r["radius_emulated"], True)),
                ("", "", "difference", r["difference"], d_r)):
            cells = [first, second, which, *(_num(v, 3, True) for v in z), rad]
            lines.append("|" + "|".join(f" {c} " if c else " " for c in cells) + "|")
    return head + "\n".join(lines)


def slide_readings(published) -> dict:
    """The published S13 slide readings as points to mark on the slide curves.

    The published curves of ``x`` and ``y`` are even in ``u2`` (the entries say so, and
    the emulation reproduces it), so each of their readings is marked at ``+u2`` and at
    ``-u2``; the rotation's readings are marked where they were read.

    Parameters
    ----------
    published : list of dict
        :func:`geogait.audit.published.load_published`.

    Returns
    -------
    dict
        ``{0: (u2, value), 1: ..., 2: ...}``, component index ``(x, y, theta)`` to two
        arrays of shape ``(k,)``.

    Examples
    --------
    >>> from geogait import audit
    >>> u, v = slide_readings(audit.load_published())[1]
    >>> u.tolist(), v.tolist()
    ([-1.0, -0.5, 0.5, 1.0], [-0.7289, -0.8068, -0.8068, -0.7289])
    """
    e = {x["id"]: x for x in published}
    out = {}
    for k, key, even in ((0, "s13_slide_zx", True), (1, "s13_slide_zy", True),
                         (2, "s13_slide_ztheta", False)):
        u, v = np.asarray(e[key]["u2"], float), np.asarray(e[key]["value"], float)
        if even:  # mirror every reading read off u2 = 0
            off = u != 0
            u, v = np.r_[-u[off], u], np.r_[v[off], v]
        order = np.argsort(u, kind="stable")
        out[k] = (u[order], v[order])
    return out
