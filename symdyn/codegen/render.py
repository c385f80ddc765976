"""Templates: where they are found, how they are rendered, and comment-safe text.

Templates live in the repository's top-level ``templates/`` folder (one folder
per target) and are packaged into the wheel as ``symdyn/templates`` (hatchling
``force-include``). :func:`template_root` looks in the installed package first
(``importlib.resources``) and falls back to the repository checkout, which is
what an editable install sees.

The jinja2 environment is strict (``StrictUndefined``: a missing variable is an
error, not an empty string) and whitespace-controlled (``trim_blocks``,
``lstrip_blocks``), and keeps the final newline, so the output is exactly what
the template lays out.

Text that comes from a spec (its description, its source name) only ever
reaches generated files through the filters :func:`c_comment_lines`,
:func:`py_comment_lines` and :func:`one_line`, which make it unable to end or
escape the comment it is in.
"""

from __future__ import annotations

import textwrap
import unicodedata
from functools import lru_cache
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path

import jinja2

from symdyn.errors import CodegenError

__all__ = ["template_root", "sincos_helper_source", "environment", "render",
           "c_comment_lines", "py_comment_lines", "one_line"]


def template_root() -> Traversable:
    """The folder holding ``c/``, ``numpy/``, ``casadi/`` and ``report/`` templates.

    Returns
    -------
    importlib.abc.Traversable
        ``symdyn/templates`` of the installed package if it is there, else the
        ``templates/`` folder of the source checkout this module belongs to.

    Raises
    ------
    CodegenError
        If neither exists (a broken installation).
    """
    packaged = resources.files("symdyn") / "templates"
    if packaged.is_dir():
        return packaged
    checkout = Path(__file__).resolve().parents[2] / "templates"
    if checkout.is_dir():
        return checkout
    raise CodegenError("the code templates are missing: neither symdyn/templates in the "
                       "installed package nor templates/ in a source checkout was found; "
                       "reinstall symdyn")


def sincos_helper_source() -> str:
    """The C source of ``symdyn_sincos_n``, the inline sine-cosine helper every
    generated C file includes (``c/symdyn_sincos.inc``), for harnesses that call it
    alone.

    Examples
    --------
    >>> "symdyn_sincos_n(int n" in sincos_helper_source()
    True
    """
    return (template_root() / "c" / "symdyn_sincos.inc").read_text(encoding="utf-8")


def _clean(line: str) -> str:
    """Replace control and other invisible format characters by spaces."""
    return "".join(" " if unicodedata.category(ch) in ("Cc", "Cf", "Zl", "Zp") else ch
                   for ch in line).rstrip()


#: Longest line of spec text in a comment (longer lines are wrapped at spaces).
WIDTH = 88


def _lines(text) -> list[str]:
    text = "" if text is None else str(text)
    lines = []
    for line in text.splitlines():
        line = _clean(line)
        lines.extend(textwrap.wrap(line, WIDTH, break_long_words=False,
                                   break_on_hyphens=False) or [""])
    return lines


def c_comment_lines(text) -> list[str]:
    """Lines of *text* that are safe inside a C block comment.

    ``*/`` (which would end the comment), ``/*`` (``-Wcomment``) and ``??``
    (trigraphs, which ``-std=c99`` enables) are broken up by a space; control
    characters become spaces; every line separator starts a new line.

    Examples
    --------
    >>> c_comment_lines("a */ int x; /* b\\nc ??/")
    ['a * / int x; / * b', 'c ? ?/']
    """
    result = []
    for line in _lines(text):
        previous = None
        while previous != line:
            previous = line
            line = line.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")
        result.append(line)
    return result


def py_comment_lines(text) -> list[str]:
    """Lines of *text* that are safe after ``# `` in Python source.

    Every line separator Python (or ``str.splitlines``) knows starts a new line and
    control characters become spaces, so no text can leave the comment.

    Examples
    --------
    >>> py_comment_lines("first\\r\\nsecond\\x0bthird\\u2028import os")
    ['first', 'second', 'third', 'import os']
    """
    return _lines(text)


def one_line(text) -> str:
    """*text* on one comment-safe line (for the stamp): lines joined by spaces.

    Examples
    --------
    >>> one_line("robots/a*/b.yaml\\n")
    'robots/a* /b.yaml'
    """
    return " ".join(line for line in c_comment_lines(text) if line)


def _loader_for(root: Traversable):
    def load(name: str):
        node = root
        for part in name.split("/"):
            node = node / part
        if not node.is_file():
            return None
        return node.read_text(encoding="utf-8")
    return jinja2.FunctionLoader(load)


@lru_cache(maxsize=None)
def environment() -> jinja2.Environment:
    """The jinja2 environment every target renders with (cached)."""
    env = jinja2.Environment(loader=_loader_for(template_root()),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True,
                             autoescape=False)
    env.filters["c_comment"] = c_comment_lines
    env.filters["py_comment"] = py_comment_lines
    env.filters["one_line"] = one_line
    return env


def render(template_name: str, /, **context) -> str:
    """Render the template *template_name* (e.g. ``"c/NAME.c.j2"``) with *context*.

    Raises
    ------
    CodegenError
        If the template is missing or uses a variable the context lacks.
    """
    try:
        template = environment().get_template(template_name)
        return template.render(**context)
    except jinja2.TemplateNotFound:
        raise CodegenError(f"template {template_name} is missing from {template_root()}") from None
    except jinja2.UndefinedError as exc:
        raise CodegenError(f"template {template_name}: {exc}") from None
