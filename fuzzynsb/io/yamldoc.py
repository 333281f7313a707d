"""YAML loading that remembers where each value came from.

The design and scenario parsers need to say *which line* of *which file* holds a bad value.
:func:`load_yaml` parses a file once into plain Python objects and keeps, for every key path,
the 1-based line of the value and (for scalars) the literal source text, so that numbers can be
read exactly as written (``0.1`` is 1/10, not the nearest double).

A document is refused before any object is built when it is larger than
:data:`~fuzzynsb.io.limits.MAX_DOCUMENT_BYTES`, nested deeper than
:data:`~fuzzynsb.io.limits.MAX_DOCUMENT_DEPTH`, or has more than
:data:`~fuzzynsb.io.limits.MAX_DOCUMENT_NODES` values once every alias is counted at its
expanded size (a "billion laughs" file of a few hundred bytes), or holds an integer longer than
Python reads from text (4,300 digits): the budget is counted on the parser's events, before any
node is built, and the count stops where the limit is passed, so the check costs at most one
pass over the text (a large file is refused after its first million values).

>>> laughs = "a: &a [x, x, x, x, x, x, x, x, x, x]\\n" + "".join(
...     f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join([f"*{chr(97 + i)}"] * 10) + "]\\n"
...     for i in range(6)
... )
>>> parse_yaml_text(laughs, Path("laughs.yaml"))
Traceback (most recent call last):
...
fuzzynsb.errors.InputError: laughs.yaml:6: invalid YAML: more than 1000000 values once aliases ...
"""

from __future__ import annotations

import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from fuzzynsb.errors import InputError
from fuzzynsb.io.limits import MAX_DOCUMENT_BYTES, MAX_DOCUMENT_DEPTH, MAX_DOCUMENT_NODES

__all__ = [
    "KeyPath",
    "YamlDocument",
    "format_key",
    "line_of",
    "load_value",
    "load_yaml",
    "parse_yaml_text",
]

KeyPath = tuple[str | int, ...]

#: PyYAML's safe loader, in C (libyaml) when PyYAML was built with it.
_Loader: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def format_key(path: KeyPath) -> str:
    """Render a key path as ``input.terms.NB[2]``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + part
    return out


@dataclass(frozen=True)
class YamlDocument:
    """A parsed YAML file with source locations.

    Attributes
    ----------
    path:
        The file the document was read from (or a label such as ``<string>``).
    data:
        The document as plain Python objects (dicts, lists, scalars).
    lines:
        1-based line of the value at each key path.
    raw:
        Literal source text of each scalar value, by key path.
    """

    path: Path
    data: Any
    lines: Mapping[KeyPath, int] = field(default_factory=dict)
    raw: Mapping[KeyPath, str] = field(default_factory=dict)

    def line(self, path: KeyPath) -> int | None:
        """Line of ``path``, or of its nearest ancestor that has one."""
        return line_of(self.lines, path)


def line_of(lines: Mapping[KeyPath, int], path: KeyPath) -> int | None:
    """The line of ``path`` in ``lines``, or of its nearest ancestor that has one."""
    p = tuple(path)
    while p not in lines:
        if not p:
            return None
        p = p[:-1]
    return lines[p]


def _walk(
    node: yaml.Node,
    path: KeyPath,
    lines: dict[KeyPath, int],
    raw: dict[KeyPath, str],
    source: Path,
    error: type[InputError],
) -> None:
    lines[path] = node.start_mark.line + 1
    if isinstance(node, yaml.ScalarNode):
        raw[path] = str(node.value)
    elif isinstance(node, yaml.SequenceNode):
        for i, child in enumerate(node.value):
            _walk(child, (*path, i), lines, raw, source, error)
    elif isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            key = str(key_node.value)
            if key in seen:
                raise error(
                    f"duplicate key {key!r}",
                    file=source,
                    line=key_node.start_mark.line + 1,
                    key=format_key((*path, key)),
                    expected="each key once",
                )
            seen.add(key)
            _walk(value_node, (*path, key), lines, raw, source, error)


# The message for a document nested deeper than MAX_DOCUMENT_DEPTH (our check or libyaml's).
_TOO_DEEP = f"nested too deeply (over {MAX_DOCUMENT_DEPTH} levels)"


#: Python's limit on the digits of an integer read from text (``sys.get_int_max_str_digits``).
_INT_DIGITS = sys.get_int_max_str_digits() or 4300
_INT_TAG = "tag:yaml.org,2002:int"
#: A plain scalar PyYAML would read as an integer, roughly (decimal, hex, octal, binary).
_INT_RE = re.compile(r"[-+]?(0x[0-9a-fA-F_]+|0b[01_]+|0o?[0-7_]+|[0-9][0-9_]*)")


def _budget(text: str, source: Path, error: type[InputError]) -> None:
    """Refuse a document too deep, too large once aliases are expanded, or with a huge integer.

    One pass over the parser's events, before any node or object is built, that stops as soon
    as a limit is passed: the running count of values (an alias counts its anchor's expanded
    size) is the size of the document once expanded.
    """
    anchors: dict[str, tuple[int, int]] = {}  # anchor -> (expanded size, height)
    stack: list[tuple[int, str | None]] = []  # open collections: (count at start, anchor)
    # the tallest child so far of each open collection (-1: none yet), and of the stream; the
    # height of a node is the depth of its deepest descendant below it (a scalar's is 0)
    heights: list[int] = [-1]
    total = 0
    aliased = False

    def refuse(message: str, event: yaml.Event, expected: str) -> InputError:
        mark = event.start_mark
        line = None if mark is None else mark.line + 1
        return error(f"invalid YAML: {message}", file=source, line=line, expected=expected)

    def too_many(event: yaml.Event) -> None:
        if total <= MAX_DOCUMENT_NODES:
            return
        if aliased:
            raise refuse(
                f"more than {MAX_DOCUMENT_NODES} values once aliases are expanded",
                event,
                "a document without deeply repeated aliases",
            )
        raise refuse(
            f"more than {MAX_DOCUMENT_NODES} values",
            event,
            f"a document of at most {MAX_DOCUMENT_NODES} values",
        )

    for event in yaml.parse(text, Loader=_Loader):
        if isinstance(event, yaml.AliasEvent):
            size, height = anchors.get(str(event.anchor), (0, 0))  # undefined: compose says so
            if any(anchor == event.anchor for _, anchor in stack):
                raise refuse(_TOO_DEEP, event, "a document without recursive aliases")
            aliased = True
        elif isinstance(event, yaml.ScalarEvent):
            size, height = 1, 0
            value = event.value
            if len(value) > _INT_DIGITS and (
                event.tag == _INT_TAG
                or (event.implicit[0] and not event.style and _INT_RE.fullmatch(value))
            ):
                raise refuse(
                    f"an integer {len(value)} characters long",
                    event,
                    f"at most {_INT_DIGITS} digits",
                )
            if event.anchor is not None:
                anchors[str(event.anchor)] = (1, 0)
        elif isinstance(event, yaml.CollectionStartEvent):
            if len(stack) > MAX_DOCUMENT_DEPTH:  # its depth: the collections around it
                raise refuse(_TOO_DEEP, event, "a document without recursive aliases")
            stack.append((total, event.anchor))
            heights.append(-1)  # no child yet
            total += 1
            too_many(event)
            continue
        elif isinstance(event, yaml.CollectionEndEvent):
            start, anchor = stack.pop()
            height = heights.pop() + 1
            heights[-1] = max(heights[-1], height)
            if anchor is not None:
                anchors[str(anchor)] = (total - start, height)
            continue
        else:  # stream and document start and end
            continue
        total += size
        heights[-1] = max(heights[-1], height)
        if len(stack) + height > MAX_DOCUMENT_DEPTH:
            raise refuse(_TOO_DEEP, event, "a document without recursive aliases")
        too_many(event)


def load_value(text: str) -> Any:
    """One YAML value (a ``--set`` override) under the budget of a document.

    Raises :class:`yaml.YAMLError` for invalid YAML and for a value over the budget (see the
    module), like :func:`yaml.safe_load`.

    >>> load_value("[1, 2.5, {a: null}]")
    [1, 2.5, {'a': None}]
    """
    try:
        _budget(text, Path("<value>"), InputError)
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        if "nesting depth" in (exc.problem or ""):  # libyaml's own limit (newer PyYAML wheels)
            raise yaml.YAMLError(_TOO_DEEP) from None
        raise
    except InputError as exc:
        raise yaml.YAMLError(exc.message.removeprefix("invalid YAML: ")) from None
    if node is None:
        return None
    try:
        return _Loader(text).construct_document(node)
    except ValueError as exc:  # a value PyYAML's constructors reject outright
        raise yaml.YAMLError(str(exc)) from None


def parse_yaml_text(
    text: str, source: Path, *, error: type[InputError] = InputError
) -> YamlDocument:
    """Parse YAML ``text`` (attributed to ``source``) into a :class:`YamlDocument`.

    The size and alias budget is checked on the parser's events (see the module) before the
    text is composed and the Python objects are constructed from it.
    """
    if len(text) > MAX_DOCUMENT_BYTES:
        raise error(
            f"document longer than {MAX_DOCUMENT_BYTES} characters",
            file=source,
            expected="a YAML file of at most 16 MiB",
        )
    try:
        _budget(text, source, error)  # before a single node is built
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = None if mark is None else mark.line + 1
        problem = exc.problem or str(exc)
        if "nesting depth" in problem:  # libyaml's own limit (newer PyYAML wheels)
            problem = _TOO_DEEP
        raise error(f"invalid YAML: {problem}", file=source, line=line) from None
    except yaml.YAMLError as exc:
        raise error(f"invalid YAML: {exc}", file=source) from None
    except RecursionError:
        raise error("invalid YAML: nested too deeply", file=source) from None
    if node is None:
        return YamlDocument(path=source, data=None)
    try:
        data = _Loader(text).construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = None if mark is None else mark.line + 1
        raise error(f"invalid YAML: {exc.problem or exc}", file=source, line=line) from None
    except yaml.YAMLError as exc:
        raise error(f"invalid YAML: {exc}", file=source) from None
    except RecursionError:
        raise error("invalid YAML: nested too deeply", file=source) from None
    except ValueError as exc:  # e.g. a value PyYAML's constructors reject outright
        raise error(f"invalid YAML: {exc}", file=source) from None
    lines: dict[KeyPath, int] = {}
    raw: dict[KeyPath, str] = {}
    if node is not None:
        try:
            _walk(node, (), lines, raw, source, error)
        except RecursionError:
            raise error("invalid YAML: nested too deeply", file=source) from None
    return YamlDocument(path=source, data=data, lines=lines, raw=raw)


def load_yaml(path: str | Path, *, error: type[InputError] = InputError) -> YamlDocument:
    """Read and parse a YAML file, raising ``error`` (an :class:`InputError`) on any problem."""
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            blob = fh.read(MAX_DOCUMENT_BYTES + 1)  # bounded: /dev/zero and FIFOs end here
        text = blob.decode("utf-8")
    except FileNotFoundError:
        raise error("file not found", file=p, expected="a readable YAML file") from None
    except IsADirectoryError:
        raise error("is a directory", file=p, expected="a readable YAML file") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:  # ValueError: a NUL in the path
        raise error(
            f"cannot read file: {exc}", file=p, expected="a readable UTF-8 YAML file"
        ) from None
    if len(blob) > MAX_DOCUMENT_BYTES:
        raise error(
            f"file larger than {MAX_DOCUMENT_BYTES} bytes",
            file=p,
            expected="a YAML file of at most 16 MiB",
        )
    return parse_yaml_text(text, p, error=error)
