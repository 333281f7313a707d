"""A tiny local Sphinx extension for the fuzzynsb docs.

``.. cliref::``
    The command-line reference, rendered from the parser itself
    (:func:`fuzzynsb.cli.build_parser`): the top-level usage and options, then one section per
    subcommand (walking the subparsers recursively) with its summary, usage, description,
    positional arguments and options. Nothing is retyped, so the page cannot drift from the
    code. (``sphinx-argparse`` is not used: it is not installed here.)

``.. reproduce-table:: PATH``
    Table 1 of ``fuzzynsb reproduce`` from its ``table1.json`` (``PATH`` relative to the
    document), with the same cells as ``table1.md``
    (:func:`fuzzynsb.experiments.table1.display_table`).

``:optdoc:`target``` / ``:optdoc:`title <target>```
    A ``:doc:`` link when the document exists, plain emphasised text otherwise: for links to
    pages that other parts of the project may not have written yet.
"""

from __future__ import annotations

import argparse
import functools
import json
import re
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective, SphinxRole
from sphinx.util.nodes import nested_parse_with_titles

__all__ = ["CliRefDirective", "OptDocRole", "ReproduceTableDirective", "cli_lines", "setup"]

_SPECIAL = re.compile(r"([\\*`|_])")
#: Option names in help texts (``--robots``, ``-h``): set as literals, so that they keep their
#: hyphens (the smart-quotes transform would turn ``--`` into an en dash).
_OPTION = re.compile(r"(?<![\w-])(--?[A-Za-z][\w-]*)")


def _esc(text: str) -> str:
    """Escape inline reST markup characters; set option names as literals."""
    parts = _OPTION.split(text)
    return "".join(
        f"``{part}``" if k % 2 else _SPECIAL.sub(r"\\\1", part) for k, part in enumerate(parts)
    )


def _help(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    if action.help is None or action.help == argparse.SUPPRESS:
        return ""
    formatter = parser._get_formatter()
    return str(formatter._expand_help(action))


def _invocation(action: argparse.Action) -> str:
    if not action.option_strings:
        return str(action.metavar or action.dest)
    if action.nargs == 0:
        return ", ".join(action.option_strings)
    metavar = action.metavar or action.dest.upper()
    if isinstance(metavar, tuple):
        metavar = " ".join(metavar)
    return ", ".join(f"{o} {metavar}" for o in action.option_strings)


def _subparsers(parser: argparse.ArgumentParser) -> argparse._SubParsersAction[Any] | None:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action
    return None


def _block(lines: list[str], text: str) -> None:
    lines += ["", ".. code-block:: text", ""]
    lines += [f"   {line}" if line else "" for line in text.rstrip().splitlines()]
    lines.append("")


def _arguments(lines: list[str], parser: argparse.ArgumentParser) -> None:
    positional = [
        a
        for a in parser._actions
        if not a.option_strings and not isinstance(a, argparse._SubParsersAction)
    ]
    optional = [a for a in parser._actions if a.option_strings]
    for title, actions in (("Positional arguments", positional), ("Options", optional)):
        if not actions:
            continue
        lines += ["", f"**{title}**", ""]
        for a in actions:
            lines.append(f"``{_invocation(a)}``")
            text = _help(parser, a)
            if a.choices is not None and not isinstance(a, argparse._SubParsersAction):
                text += " (choices: " + ", ".join(str(c) for c in a.choices) + ")"
            lines.append(f"   {_esc(text) if text else '(no description)'}")
        lines.append("")


def _fix_width(parser: argparse.ArgumentParser, width: int = 80) -> None:
    """Format usage at a fixed width, whatever the terminal of the build."""
    parser.formatter_class = functools.partial(argparse.HelpFormatter, width=width)
    sub = _subparsers(parser)
    if sub is not None:
        for child in sub.choices.values():
            _fix_width(child, width)


def cli_lines(parser: argparse.ArgumentParser, *, levels: str = "-~^\"'") -> list[str]:
    """reST for ``parser`` and every subcommand under it (section underlines ``levels``)."""
    _fix_width(parser)
    lines: list[str] = []
    _block(lines, parser.format_usage())
    if parser.description:
        lines += ["", _esc(parser.description), ""]
    _arguments(lines, parser)
    _walk(lines, parser, levels, 0)
    return lines


def _walk(lines: list[str], parser: argparse.ArgumentParser, levels: str, depth: int) -> None:
    sub = _subparsers(parser)
    if sub is None:
        return
    summaries = {a.dest: a.help or "" for a in sub._choices_actions}
    for name, child in sub.choices.items():
        title = child.prog
        lines += ["", title, levels[min(depth, len(levels) - 1)] * len(title), ""]
        if summaries.get(name):
            lines += [f"*{_esc(summaries[name])}*", ""]
        _block(lines, child.format_usage())
        if child.description:
            lines += ["", _esc(child.description), ""]
        _arguments(lines, child)
        if child.epilog:
            lines += ["", _esc(child.epilog), ""]
        _walk(lines, child, levels, depth + 1)


class CliRefDirective(SphinxDirective):
    """``.. cliref::`` (optional argument: the section underline characters, e.g. ``-~``)."""

    optional_arguments = 1
    has_content = False

    def run(self) -> list[nodes.Node]:
        from fuzzynsb.cli import build_parser

        levels = self.arguments[0] if self.arguments else "-~^\"'"
        parser = build_parser()
        parser.prog = "fuzzynsb"
        text = StringList(cli_lines(parser, levels=levels), source="<fuzzynsb.cli parser>")
        node = nodes.section()
        node.document = self.state.document
        nested_parse_with_titles(self.state, text, node)
        return list(node.children)


class ReproduceTableDirective(SphinxDirective):
    """``.. reproduce-table:: _static/reproduce/table1.json``."""

    required_arguments = 1
    has_content = False

    def run(self) -> list[nodes.Node]:
        from fuzzynsb.experiments import display_table

        rel, path = self.env.relfn2path(self.arguments[0], self.env.docname)
        self.env.note_dependency(rel)
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        head, rows = display_table(data)
        lines = [".. list-table::", "   :header-rows: 1", ""]
        for row in [head, *rows]:
            lines.append(f"   * - {_esc(row[0])}")
            lines += [f"     - {_esc(cell)}" for cell in row[1:]]
        container = nodes.container()
        self.state.nested_parse(StringList(lines, source=str(path)), self.content_offset, container)
        return list(container.children)


class OptDocRole(SphinxRole):
    """``:optdoc:``: a ``:doc:`` link if the target document exists, else plain text."""

    def run(self) -> tuple[list[nodes.Node], list[nodes.system_message]]:
        m = re.match(r"^(.*?)\s*<([^<>]+)>$", self.text)
        title, target = (m.group(1), m.group(2)) if m else (self.text, self.text)
        docname = target.lstrip("/")
        if docname in self.env.found_docs:
            role = self.env.get_domain("std").role("doc")
            if role is not None:
                result: tuple[list[nodes.Node], list[nodes.system_message]] = role(
                    "doc", self.rawtext, self.text, self.lineno, self.inliner, {}, []
                )
                return result
        return [nodes.emphasis(title, title)], []


def setup(app: Any) -> dict[str, Any]:
    """Register the directives and the role."""
    app.add_directive("cliref", CliRefDirective)
    app.add_directive("reproduce-table", ReproduceTableDirective)
    app.add_role("optdoc", OptDocRole())
    return {"version": "0.1", "parallel_read_safe": True, "parallel_write_safe": True}
