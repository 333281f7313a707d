"""YAML loading that remembers where each value came from.

The design and scenario parsers need to say *which line* of *which file* holds a bad value.
:func:`load_yaml` parses a file once into plain Python objects and keeps, for every key path,
the 1-based line of the value and (for scalars) the literal source text, so that numbers can be
read exactly as written (``0.1`` is 1/10, not the nearest double).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from fuzzynsb.errors import InputError

__all__ = [
    "KeyPath",
    "YamlDocument",
    "format_key",
    "line_of",
    "load_yaml",
    "parse_yaml_text",
]

KeyPath = tuple[str | int, ...]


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


def parse_yaml_text(
    text: str, source: Path, *, error: type[InputError] = InputError
) -> YamlDocument:
    """Parse YAML ``text`` (attributed to ``source``) into a :class:`YamlDocument`."""
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = None if mark is None else mark.line + 1
        problem = exc.problem or str(exc)
        raise error(f"invalid YAML: {problem}", file=source, line=line) from None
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
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error("file not found", file=p, expected="a readable YAML file") from None
    except IsADirectoryError:
        raise error("is a directory", file=p, expected="a readable YAML file") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:  # ValueError: a NUL in the path
        raise error(
            f"cannot read file: {exc}", file=p, expected="a readable UTF-8 YAML file"
        ) from None
    return parse_yaml_text(text, p, error=error)
