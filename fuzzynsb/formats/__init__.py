"""Designs in and out: MATLAB ``.fis``, IEC 61131-7 FCL, fuzzylite FLL and scikit-fuzzy objects.

Every reader turns a file into the same validated :class:`~fuzzynsb.fuzzy.spec.RuleSpec` as a
``rules.yaml`` would give (through :func:`fuzzynsb.fuzzy.rules.parse_rules`, so the checks are
the same ones), and every writer writes one back; :mod:`~fuzzynsb.formats.dispatch` chooses by
extension. The readers share a draft of the design (:mod:`~fuzzynsb.formats.draft`) and the
``fuzzynsb:`` comment of written files (:mod:`~fuzzynsb.formats.metadata`); one
module per format: :mod:`~fuzzynsb.formats.fis`, :mod:`~fuzzynsb.formats.fcl`,
:mod:`~fuzzynsb.formats.fll`, :mod:`~fuzzynsb.formats.skfuzzy`. What each reads, refuses and
maps to the paper's centre-average eq. (3) is in ``docs/formats.rst``.

>>> from fuzzynsb.formats import design_text, parse_design
>>> from fuzzynsb.fuzzy import partition_spec
>>> spec = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
>>> parse_design(design_text(spec, "fis"), "fis").centers_exact == spec.centers_exact
True

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, :mod:`fuzzynsb.fuzzy`, numpy and
scikit-fuzzy.
"""

from __future__ import annotations

from fuzzynsb.formats.dispatch import (
    EXTENSIONS,
    FORMATS,
    Format,
    design_text,
    format_of,
    load_design,
    load_spec,
    parse_design,
    parse_distance,
    write_design,
)
from fuzzynsb.formats.fcl import fcl_text, parse_fcl
from fuzzynsb.formats.fis import fis_text, parse_fis
from fuzzynsb.formats.fll import fll_text, parse_fll
from fuzzynsb.formats.skfuzzy import from_control_system, to_control_system

__all__ = [
    "EXTENSIONS",
    "FORMATS",
    "Format",
    "design_text",
    "fcl_text",
    "fis_text",
    "fll_text",
    "format_of",
    "from_control_system",
    "load_design",
    "load_spec",
    "parse_design",
    "parse_distance",
    "parse_fcl",
    "parse_fis",
    "parse_fll",
    "to_control_system",
    "write_design",
]
