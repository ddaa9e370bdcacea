"""Small Sphinx extension for the geogait book (HTML builder only).

Loaded through ``sphinx: extra_extensions`` in ``book/_config.yml``; the nox session ``book``
puts ``tools/`` on ``PYTHONPATH`` so Sphinx can import it. It

* **shows animations as light videos**: an image whose bytes are a poster
  ``<build>/animations/NAME.png`` written by ``FigurePublisher.animation`` (next to
  ``NAME.mp4``) becomes ``<video controls preload="none" poster=...>``; the video and its
  poster are copied to ``_videos/`` in the HTML output, and the video loads only when the
  reader presses play;
* **links figures to their full-size SVG**: an image whose bytes are a figure
  ``<build>/figures/NAME.png`` with a ``NAME.svg`` beside it (``FigurePublisher`` writes
  both and glues the PNG) is wrapped in a link to the SVG, copied to ``_figures/``;
* **gives every figure alt text**: an image (or video) inside a figure without ``:alt:``
  gets the caption's first sentence;
* **lightens the pages** (``build-finished``): copies only the MathJax that the book
  loads (``tex-chtml.js``, its CHTML fonts, the TeX extensions it may autoload and the
  small accessibility components; not the 4 MB speech-rule engine nor the other
  combined builds) instead of all 24 MB of sphinx-mathjax-offline, removes the theme's
  1.5 MB ``fontawesome.js`` (the icons come from the theme's CSS web font, which every
  page loads anyway) from every page, and deletes source maps, the icon fonts' TrueType
  copies, the theme's message catalogues and the stale ``_sources/`` of earlier builds;
* **numbers every table of a chapter** (``doctree-read``; a page ``NN_name`` is chapter
  NN): a table without a caption takes as caption the paragraph right before it when
  that paragraph opens with bold text (the book's way to introduce a table: "**Gain
  schedules of the trot**: size of ..."; the paragraph moves into the caption), else the
  title of its section; with an id, Sphinx's ``numfig`` then numbers it "Table NN.k"
  like the figures (:func:`caption_tables`);
* **ships** ``_static/geogait.js`` and ``_static/geogait.css`` (:data:`SCRIPT`,
  :data:`STYLE`), loaded by every page: the sidebar toggles work again (sphinx-book-theme
  1.3.0 renders its own ``.primary-toggle``/``.secondary-toggle`` buttons in the article
  header, pydata-sphinx-theme 0.17 adds a second pair in its navbar, and both themes wire
  up only the *first* of each, ``document.querySelector``, which is the hidden navbar
  one: pydata-sphinx-theme issue 2451; the script forwards a click on any other toggle
  to the wired one, which opens the sidebar dialog on a narrow screen and collapses the
  sidebar on a wide one); search result snippets show math as plain text, not raw TeX
  (Sphinx builds a snippet from the fetched page's text, where the math is still
  ``\\(u_1 = 1\\)``: the script rewrites each math element with :data:`SCRIPT`'s
  ``texToText`` first); long code and file names in table cells wrap, so a table (the
  recordings of "Run it yourself") fits the column instead of hiding its last column
  behind a scroll bar, and so does the general index;
* drops duplicate ``<script>`` entries of a page (same file -- ``None`` and ``""`` both
  meaning an inline script -- and same attributes, whatever the priority):
  jupyter-book 1 + sphinx-thebe 0.3.1 insert the inline script ``const THEBE_JS_URL = ...``
  twice, which throws "Identifier 'THEBE_JS_URL' has already been declared" in every
  page (the browser test fails on JavaScript exceptions).

``<build>`` is the config value ``geogait_build_dir``, by default the parent of the
book's source folder (the book is built in ``build/book/``, the notebooks write to
``build/``). Images are recognised by their bytes (sha256), because myst-nb writes a glued
image under the hash of its content, not under its name.
"""

from __future__ import annotations

import hashlib
import html
import importlib.util
import re
import shutil
from pathlib import Path

from docutils import nodes

#: MathJax files the book needs, relative to sphinx-mathjax-offline's ``static/mathjax``.
MATHJAX_KEEP = ("tex-chtml.js", "output/chtml", "input/tex/extensions", "a11y")
MATHJAX_PATH = "mathjax/tex-chtml.js"
#: The theme's font-awesome script (icons come from its CSS web font instead).
FONTAWESOME_TAG = re.compile(r'\s*<script defer src="[^"]*_static/scripts/fontawesome\.js'
                             r'[^"]*"></script>')
SENTENCE_END = re.compile(r"(?<=[.!?])\s+(?=[A-Z])")
ABBREVIATIONS = ("Fig.", "Figs.", "Sec.", "Secs.", "eq.", "eqs.", "e.g.", "i.e.", "cf.", "vs.")
VIDEO_HTML = (
    '<video class="geogait-video" controls preload="none" playsinline width="{w}" '
    'height="{h}" poster="{poster}" aria-label="{alt}" title="{alt}" '
    'style="max-width: 100%; height: auto;">'
    '<source src="{video}" type="video/mp4">'
    '<a href="{video}">Download the animation (MP4)</a></video>'
)


CHAPTER_DOC = re.compile(r"^\d\d_")
#: Loaded by every page (``defer``): see the module docstring.
SCRIPT = r"""// geogait book: sidebar toggles, plain-text math in search snippets
(() => {
  // Both themes wire up only the first .primary-toggle / .secondary-toggle (the navbar's,
  // hidden); a click on any other one clicks the wired one.
  const forwardToggles = () => {
    for (const kind of ["primary", "secondary"]) {
      const [wired, ...others] = document.querySelectorAll(`.${kind}-toggle`);
      for (const button of others) {
        button.addEventListener("click", (event) => {
          event.preventDefault();
          event.stopPropagation();
          wired.click();
        });
      }
    }
  };
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", forwardToggles);
  } else {
    forwardToggles();
  }

  const NAMES = {
    alpha: "α", beta: "β", gamma: "γ", delta: "δ", epsilon: "ε", varepsilon: "ε",
    zeta: "ζ", eta: "η", theta: "θ", vartheta: "ϑ", iota: "ι", kappa: "κ", lambda: "λ",
    mu: "μ", nu: "ν", xi: "ξ", pi: "π", rho: "ρ", sigma: "σ", tau: "τ", upsilon: "υ",
    phi: "ϕ", varphi: "φ", chi: "χ", psi: "ψ", omega: "ω", Gamma: "Γ", Delta: "Δ",
    Theta: "Θ", Lambda: "Λ", Xi: "Ξ", Pi: "Π", Sigma: "Σ", Phi: "Φ", Psi: "Ψ", Omega: "Ω",
    in: "∈", notin: "∉", times: "×", cdot: "·", to: "→", rightarrow: "→", mapsto: "↦",
    le: "≤", leq: "≤", ge: "≥", geq: "≥", ne: "≠", neq: "≠", pm: "±", mp: "∓", infty: "∞",
    partial: "∂", nabla: "∇", sum: "Σ", prod: "Π", int: "∫", approx: "≈", sim: "∼",
    equiv: "≡", propto: "∝", ldots: "…", dots: "…", cdots: "⋯", circ: "∘", ast: "∗",
    star: "⋆", mid: "|", vert: "|", lvert: "|", rvert: "|", Vert: "‖", lVert: "‖",
    rVert: "‖", langle: "⟨", rangle: "⟩", sqrt: "√", perp: "⊥", subset: "⊂",
    subseteq: "⊆", cup: "∪", cap: "∩", forall: "∀", exists: "∃", ell: "ℓ", prime: "′",
    top: "⊤", dagger: "†", sin: "sin", cos: "cos", tan: "tan", cot: "cot", arg: "arg",
    exp: "exp", log: "log", ln: "ln", min: "min", max: "max", det: "det", lim: "lim",
  };
  const SUB = {"0": "₀", "1": "₁", "2": "₂", "3": "₃", "4": "₄", "5": "₅", "6": "₆",
    "7": "₇", "8": "₈", "9": "₉", "+": "₊", "-": "₋", "=": "₌", "(": "₍", ")": "₎",
    a: "ₐ", e: "ₑ", h: "ₕ", i: "ᵢ", j: "ⱼ", k: "ₖ", l: "ₗ", m: "ₘ", n: "ₙ", o: "ₒ",
    p: "ₚ", r: "ᵣ", s: "ₛ", t: "ₜ", u: "ᵤ", v: "ᵥ", x: "ₓ"};
  const SUP = {"0": "⁰", "1": "¹", "2": "²", "3": "³", "4": "⁴", "5": "⁵", "6": "⁶",
    "7": "⁷", "8": "⁸", "9": "⁹", "+": "⁺", "-": "⁻", "−": "⁻", "=": "⁼", "(": "⁽",
    ")": "⁾", n: "ⁿ", i: "ⁱ", T: "ᵀ", "*": "*", "′": "′"};
  // a sub- or superscript in Unicode when every character has one, else "_body"/"^body"
  // (marked \u0003/\u0004 until the end, so that it is not scripted again)
  const script = (body, op) => {
    const table = op === "_" ? SUB : SUP;
    const chars = Array.from(body.replace(/\s+/g, ""));
    return chars.every((c) => c in table) ? chars.map((c) => table[c]).join("")
      : (op === "_" ? "\u0003" : "\u0004") + body;
  };
  // TeX of one math element -> readable plain text (what a search snippet shows)
  const texToText = (tex) => {
    let t = tex.replace(/\\[()\[\]]|\$\$/g, " ");
    t = t.replace(/\\(begin|end)\{[^{}]*\}(\{[^{}]*\})?/g, " ")
      .replace(/\\(label|tag)\{[^{}]*\}/g, "")
      .replace(/\\\{/g, "\u0001").replace(/\\\}/g, "\u0002")
      .replace(/\\\\/g, " ").replace(/&/g, " ")
      .replace(/\\(left|right|big|Big|bigg|Bigg)(?![A-Za-z])\\?/g, "")
      .replace(/\\[,;:! ]|\\q?quad(?![A-Za-z])|~/g, " ");
    for (let k = 0; k < 4; k++) {  // innermost groups first
      t = t.replace(/\\[td]?frac\{([^{}]*)\}\{([^{}]*)\}/g, "($1)/($2)")
        .replace(/\\(operatorname\*?|text\w*|math\w*|boldsymbol|bm|hat|widehat|bar|overline|tilde|widetilde|vec|dot|ddot)\{([^{}]*)\}/g, "$2")
        .replace(/([_^])\{([^{}]*)\}/g, (m, op, body) => script(body, op));
    }
    t = t.replace(/\\([A-Za-z]+)/g, (m, name) => NAMES[name] ?? "")
      .replace(/([_^])(\S)/g, (m, op, c) => script(c, op))
      .replace(/[{}]/g, "").replace(/\u0001/g, "{").replace(/\u0002/g, "}")
      .replace(/\u0003/g, "_").replace(/\u0004/g, "^");
    return t.replace(/\s+/g, " ").trim();
  };
  window.geogaitTexToText = texToText;
  const plainMath = () => {
    if (typeof Search === "undefined" || !Search.htmlToText) return;
    const htmlToText = Search.htmlToText;
    Search.htmlToText = (htmlString, anchor) => {
      const doc = new DOMParser().parseFromString(htmlString, "text/html");
      doc.querySelectorAll(".math").forEach((el) => {
        const number = el.querySelector(".eqno");  // a displayed equation's "(6.1)#"
        const label = number ? ` ${number.textContent.replace("#", "").trim()}` : "";
        if (number) number.remove();
        el.textContent = ` ${texToText(el.textContent)}${label} `;
      });
      return htmlToText(doc.documentElement.outerHTML, anchor);
    };
  };
  if (typeof Search !== "undefined") {
    plainMath();
  } else {
    document.addEventListener("DOMContentLoaded", plainMath);
  }
})();
"""
#: Loaded by every page: see the module docstring.
STYLE = """/* geogait book: tables fit the column (long code and file names in a cell wrap) */
.bd-article table code.literal, .bd-article table code.literal span.pre {
  white-space: normal;
  overflow-wrap: anywhere;
}
table.indextable { table-layout: fixed; width: 100%; }
table.indextable td { overflow-wrap: anywhere; }
"""


def first_sentence(text: str, limit: int = 300) -> str:
    """The first sentence of ``text`` (whitespace collapsed), at most ``limit`` characters.

    A sentence ends at ``.``, ``!`` or ``?`` followed by a capital letter, except after
    the abbreviations a caption uses ("Fig.", "Sec.", "eq.", "e.g.", ...).

    >>> first_sentence("The trot (paper Fig. 4b). Arrows: the body frame.")
    'The trot (paper Fig. 4b).'
    >>> first_sentence("See Fig. 4c for the panel.  More text.")
    'See Fig. 4c for the panel.'
    """
    text = " ".join(text.split())
    for match in SENTENCE_END.finditer(text):
        head = text[: match.start()]
        if not head.endswith(ABBREVIATIONS):
            text = head
            break
    if len(text) > limit:
        text = text[: limit - 1].rsplit(" ", 1)[0] + "\u2026"
    return text


def plain_text(node) -> str:
    """Text of a docutils ``node`` for alt text: math without TeX backslashes and braces.

    >>> from docutils import nodes
    >>> p = nodes.paragraph("", "", nodes.Text("field "), nodes.math("", r"\\vec A^{x}"))
    >>> plain_text(p)
    'field vec A^x'
    """
    parts = []
    for child in node.findall(lambda n: isinstance(n, (nodes.Text, nodes.math))):
        if isinstance(child, nodes.math):
            parts.append(re.sub(r"[\\{}$]", "", child.astext()))
        elif not isinstance(child.parent, nodes.math):
            parts.append(child.astext())
    return "".join(parts)


def _bold_lead(node) -> bool:
    """Whether ``node`` is a paragraph that opens with bold text."""
    if not isinstance(node, nodes.paragraph):
        return False
    first = next((c for c in node.children
                  if not (isinstance(c, nodes.Text) and not c.astext().strip())), None)
    return isinstance(first, nodes.strong)


def caption_tables(doctree) -> int:
    """Give every table of ``doctree`` without a caption one, and an id; return how many.

    The caption is the bold-led paragraph right before the table (moved into the caption,
    a final colon dropped), else a copy of the title of the table's section.

    >>> from docutils import nodes
    >>> from docutils.frontend import get_default_settings
    >>> from docutils.parsers.rst import Parser
    >>> from docutils.utils import new_document
    >>> doc = new_document("t", get_default_settings(Parser))
    >>> lead = nodes.paragraph("", "", nodes.strong("", "Speeds"), nodes.Text(" per gait:"))
    >>> doc += nodes.section("", nodes.title("", "Gaits"), lead, nodes.table())
    >>> caption_tables(doc), doc[0][1][0].astext(), len(doc[0])
    (1, 'Speeds per gait', 2)
    """
    count = 0
    for table in list(doctree.findall(nodes.table)):
        if any(isinstance(c, nodes.title) for c in table.children):
            continue
        parent = table.parent
        index = parent.index(table)
        before = parent[index - 1] if index else None
        if _bold_lead(before):
            title = nodes.title("", "", *before.children)
            parent.remove(before)
            last = title[-1] if len(title) else None
            if isinstance(last, nodes.Text) and last.rstrip().endswith(":"):
                title[-1] = nodes.Text(last.rstrip()[:-1])
        else:
            section = next((a for a in _ancestors(table) if isinstance(a, nodes.section)), None)
            if section is None or not isinstance(section[0], nodes.title):
                continue
            title = nodes.title("", "", *[c.deepcopy() for c in section[0].children])
        table.insert(0, title)
        if not table["ids"]:
            doctree.set_id(table)
        count += 1
    return count


def _ancestors(node):
    while node.parent is not None:
        node = node.parent
        yield node


def _number_tables(app, doctree):
    if CHAPTER_DOC.match(app.env.docname):
        caption_tables(doctree)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _catalogue(build: Path) -> dict:
    """sha256 of each published PNG -> (kind, PNG path, companion path)."""
    found = {}
    for png in sorted((build / "figures").glob("*.png")):
        svg = png.with_suffix(".svg")
        if svg.exists():
            found[_sha256(png)] = ("figure", png, svg)
    for png in sorted((build / "animations").glob("*.png")):
        mp4 = png.with_suffix(".mp4")
        if mp4.exists():
            found[_sha256(png)] = ("animation", png, mp4)
    return found


def _copy(src: Path, folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    dst = folder / src.name
    if not dst.exists() or dst.stat().st_size != src.stat().st_size \
            or dst.stat().st_mtime < src.stat().st_mtime:
        shutil.copy2(src, dst)


def _image_file(app, docname: str, uri: str) -> Path | None:
    for base in (Path(app.srcdir), (Path(app.srcdir) / docname).parent):
        path = (base / uri).resolve()
        if path.is_file():
            return path
    return None


def _png_size(path: Path) -> tuple:
    head = path.read_bytes()[:24]
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def _resolve_figures(app, doctree, docname):
    """Videos for animation posters, SVG links for figures, alt text from captions."""
    if app.builder.format != "html":
        return
    build = Path(app.config.geogait_build_dir or Path(app.srcdir).parent)
    if not hasattr(app, "_geogait_catalogue"):
        app._geogait_catalogue = _catalogue(build)
    catalogue = app._geogait_catalogue
    root = "../" * docname.count("/")
    out = Path(app.outdir)
    for image in list(doctree.findall(nodes.image)):
        figure = image.parent if isinstance(image.parent, nodes.figure) else None
        alt = image.get("alt", "")
        if figure is not None and not alt:
            caption = figure.next_node(nodes.caption)
            alt = first_sentence(plain_text(caption)) if caption is not None else ""
            if alt:
                image["alt"] = alt
        path = _image_file(app, docname, image["uri"])
        entry = catalogue.get(_sha256(path)) if path else None
        if entry is None:
            continue
        kind, png, companion = entry
        if kind == "animation":
            _copy(png, out / "_videos")
            _copy(companion, out / "_videos")
            w, h = _png_size(png)
            raw = VIDEO_HTML.format(w=w, h=h, alt=html.escape(alt or png.stem, quote=True),
                                    poster=f"{root}_videos/{png.name}",
                                    video=f"{root}_videos/{companion.name}")
            image.replace_self(nodes.raw("", raw, format="html", classes=["geogait-animation"]))
        elif not isinstance(image.parent, nodes.reference):
            _copy(companion, out / "_figures")
            link = nodes.reference("", "", refuri=f"{root}_figures/{companion.name}",
                                   reftitle="full-size SVG", classes=["geogait-svg-link"])
            image.replace_self(link)
            link += image


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not isinstance(scripts, list):
        return
    seen = set()
    unique = []
    for js in scripts:
        attributes = getattr(js, "attributes", {}) or {}
        filename = getattr(js, "filename", js) or ""  # None and "" both mean inline
        key = (str(filename), tuple(sorted(attributes.items())))
        if key in seen:
            continue
        seen.add(key)
        unique.append(js)
    context["script_files"] = unique


def mathjax_source() -> Path:
    """The full MathJax 3 of the installed sphinx-mathjax-offline (its ``static/mathjax``)."""
    spec = importlib.util.find_spec("sphinx-mathjax-offline")
    if spec is None or spec.origin is None:
        raise RuntimeError("sphinx-mathjax-offline is not installed (requirements.txt pins it)")
    return Path(spec.origin).parent / "static" / "mathjax"


def copy_mathjax(static: Path) -> None:
    """Replace ``static/mathjax`` with the subset :data:`MATHJAX_KEEP` of MathJax."""
    src, dst = mathjax_source(), static / "mathjax"
    shutil.rmtree(dst, ignore_errors=True)
    for rel in MATHJAX_KEEP:
        if (src / rel).is_dir():
            shutil.copytree(src / rel, dst / rel)
        else:
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src / rel, dst / rel)


def lighten(outdir: Path) -> None:
    """Drop what no page loads: font-awesome's script, source maps, the TrueType copies of
    the icon fonts (every browser takes the WOFF2 listed first), the theme's message
    catalogues (used when Sphinx builds, not by the pages) and stale ``_sources/``."""
    for page in outdir.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        lighter = FONTAWESOME_TAG.sub("", text)
        if lighter != text:
            page.write_text(lighter, encoding="utf-8")
    static = outdir / "_static"
    unused = {*static.rglob("*.map"), *static.glob("scripts/fontawesome.js*"),
              *static.glob("vendor/fontawesome/webfonts/*.ttf")}
    for path in unused:
        path.unlink(missing_ok=True)
    shutil.rmtree(static / "locales", ignore_errors=True)
    shutil.rmtree(outdir / "_sources", ignore_errors=True)


def _build_finished(app, exc):
    if exc is not None or app.builder.format != "html":
        return
    copy_mathjax(Path(app.outdir) / "_static")
    (Path(app.outdir) / "_static" / "geogait.js").write_text(SCRIPT, encoding="utf-8")
    (Path(app.outdir) / "_static" / "geogait.css").write_text(STYLE, encoding="utf-8")
    lighten(Path(app.outdir))


def _config_inited(app, config):
    config.mathjax_path = MATHJAX_PATH


def setup(app):
    """Sphinx entry point."""
    app.add_config_value("geogait_build_dir", "", "env")
    app.connect("config-inited", _config_inited)
    app.connect("html-page-context", _dedupe_scripts, priority=900)
    app.connect("doctree-read", _number_tables)
    app.connect("doctree-resolved", _resolve_figures)
    app.add_js_file("geogait.js", loading_method="defer")
    app.add_css_file("geogait.css")
    app.connect("build-finished", _build_finished, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
