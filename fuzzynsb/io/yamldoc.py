"""YAML loading that remembers where each value came from.

The design and scenario parsers need to say *which line* of *which file* holds a bad value.
:func:`load_yaml` parses a file once into plain Python objects and keeps, for every key path,
the 1-based line of the value and (for scalars) the literal source text, so that numbers can be
read exactly as written (``0.1`` is 1/10, not the nearest double).

A document is refused before any object is built when it is larger than
:data:`~fuzzynsb.io.limits.MAX_DOCUMENT_BYTES`, nested deeper than
:data:`~fuzzynsb.io.limits.MAX_DOCUMENT_DEPTH`, or has more than
:data:`~fuzzynsb.io.limits.MAX_DOCUMENT_NODES` nodes once every alias is counted at its
expanded size (a "billion laughs" file of a few hundred bytes): the budget is counted on the
composed node graph, where an alias is one shared node, so the check itself costs one pass over
the text.

>>> laughs = "a: &a [x, x, x, x, x, x, x, x, x, x]\\n" + "".join(
...     f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join([f"*{chr(97 + i)}"] * 10) + "]\\n"
...     for i in range(6)
... )
>>> parse_yaml_text(laughs, Path("laughs.yaml"))
Traceback (most recent call last):
...
fuzzynsb.errors.InputError: laughs.yaml: invalid YAML: more than 1000000 values once aliases ...
"""

from __future__ import annotations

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


def _budget(node: yaml.Node, source: Path, error: type[InputError]) -> None:
    """Refuse a node graph too deep or too large once aliases are expanded."""
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()

    def size(n: yaml.Node, depth: int) -> int:
        key = id(n)
        if key in sizes:
            return sizes[key]
        if depth > MAX_DOCUMENT_DEPTH or key in open_nodes:  # too deep, or a recursive alias
            raise error(
                f"invalid YAML: {_TOO_DEEP}",
                file=source,
                line=n.start_mark.line + 1,
                expected="a document without recursive aliases",
            )
        open_nodes.add(key)
        total = 1
        if isinstance(n, yaml.SequenceNode):
            total += sum(size(c, depth + 1) for c in n.value)
        elif isinstance(n, yaml.MappingNode):
            total += sum(size(k, depth + 1) + size(v, depth + 1) for k, v in n.value)
        open_nodes.discard(key)
        if total > MAX_DOCUMENT_NODES:
            raise error(
                f"invalid YAML: more than {MAX_DOCUMENT_NODES} values once aliases are expanded",
                file=source,
                expected="a document without deeply repeated aliases",
            )
        sizes[key] = total
        return total

    size(node, 0)


def load_value(text: str) -> Any:
    """One YAML value (a ``--set`` override) under the budget of a document.

    Raises :class:`yaml.YAMLError` for invalid YAML and for a value over the budget (see the
    module), like :func:`yaml.safe_load`.

    >>> load_value("[1, 2.5, {a: null}]")
    [1, 2.5, {'a': None}]
    """
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        if "nesting depth" in (exc.problem or ""):  # libyaml's own limit (newer PyYAML wheels)
            raise yaml.YAMLError(_TOO_DEEP) from None
        raise
    if node is None:
        return None
    try:
        _budget(node, Path("<value>"), InputError)
    except InputError as exc:
        raise yaml.YAMLError(exc.message.removeprefix("invalid YAML: ")) from None
    return _Loader(text).construct_document(node)


def parse_yaml_text(
    text: str, source: Path, *, error: type[InputError] = InputError
) -> YamlDocument:
    """Parse YAML ``text`` (attributed to ``source``) into a :class:`YamlDocument`.

    The text is composed once; the size and alias budget is checked on the node graph (see the
    module) before the Python objects are constructed from it.
    """
    if len(text) > MAX_DOCUMENT_BYTES:
        raise error(
            f"document longer than {MAX_DOCUMENT_BYTES} characters",
            file=source,
            expected="a YAML file of at most 16 MiB",
        )
    try:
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
    _budget(node, source, error)  # before a single object is built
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
