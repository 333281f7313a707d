"""Input and output, kept out of the mathematics.

Holds YAML reading that remembers each value's line (:mod:`~fuzzynsb.io.yamldoc`), the one
validation layer for API arguments and document values (:mod:`~fuzzynsb.io.validate`), atomic
writes of files and folders (:mod:`~fuzzynsb.io.atomic`) and the terminal progress bar
(:mod:`~fuzzynsb.io.progress`). The names most programs need are re-exported here.

May import: the standard library, PyYAML and :mod:`fuzzynsb.errors`; nothing else of fuzzynsb.
"""

from __future__ import annotations

from fuzzynsb.io.atomic import atomic_path, write_bytes, write_json, write_text
from fuzzynsb.io.progress import Progress
from fuzzynsb.io.validate import Reader, dimension, integer, positive_number, robot_count
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, format_key, load_yaml, parse_yaml_text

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
