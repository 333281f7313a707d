"""Input and output, kept out of the mathematics.

Holds YAML reading that remembers each value's line (:mod:`~fuzzynsb.io.yamldoc`), the one
validation layer for API arguments and document values (:mod:`~fuzzynsb.io.validate`), atomic
writes of files and folders (:mod:`~fuzzynsb.io.atomic`), strict JSON
(:mod:`~fuzzynsb.io.jsontext`), the resource limits (:mod:`~fuzzynsb.io.limits`) and the
terminal progress bar (:mod:`~fuzzynsb.io.progress`). The names most programs need are
re-exported here, lazily (:pep:`562`): importing one module of the package does not import the
others (``fuzzynsb --help`` stays quick).

May import: the standard library, PyYAML and :mod:`fuzzynsb.errors`; nothing else of fuzzynsb.

>>> from fuzzynsb.io import robot_count
>>> robot_count(3)
3
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

if TYPE_CHECKING:  # for type checkers; at run time see __getattr__
    from fuzzynsb.io.atomic import atomic_path, write_bytes, write_json, write_text
    from fuzzynsb.io.progress import Progress
    from fuzzynsb.io.validate import Reader, dimension, integer, positive_number, robot_count
    from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, format_key, load_yaml, parse_yaml_text

#: The module of each re-exported name.
_EXPORTS: dict[str, str] = {
    "KeyPath": "yamldoc",
    "Progress": "progress",
    "Reader": "validate",
    "YamlDocument": "yamldoc",
    "atomic_path": "atomic",
    "dimension": "validate",
    "format_key": "yamldoc",
    "integer": "validate",
    "load_yaml": "yamldoc",
    "parse_yaml_text": "yamldoc",
    "positive_number": "validate",
    "robot_count": "validate",
    "write_bytes": "atomic",
    "write_json": "atomic",
    "write_text": "atomic",
}

__all__ = [
    "KeyPath",
    "Progress",
    "Reader",
    "YamlDocument",
    "atomic_path",
    "dimension",
    "format_key",
    "integer",
    "load_yaml",
    "parse_yaml_text",
    "positive_number",
    "robot_count",
    "write_bytes",
    "write_json",
    "write_text",
]


__getattr__, __dir__ = lazy_exports(
    "fuzzynsb.io",
    {name: f"fuzzynsb.io.{module}" for name, module in _EXPORTS.items()},
    globals(),
    __all__,
)
