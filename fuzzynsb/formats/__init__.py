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

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.formats.dispatch import EXTENSIONS as EXTENSIONS
    from fuzzynsb.formats.dispatch import FORMATS as FORMATS
    from fuzzynsb.formats.dispatch import Format as Format
    from fuzzynsb.formats.dispatch import design_text as design_text
    from fuzzynsb.formats.dispatch import format_of as format_of
    from fuzzynsb.formats.dispatch import load_design as load_design
    from fuzzynsb.formats.dispatch import load_spec as load_spec
    from fuzzynsb.formats.dispatch import parse_design as parse_design
    from fuzzynsb.formats.dispatch import parse_distance as parse_distance
    from fuzzynsb.formats.dispatch import write_design as write_design
    from fuzzynsb.formats.fcl import fcl_text as fcl_text
    from fuzzynsb.formats.fcl import parse_fcl as parse_fcl
    from fuzzynsb.formats.fis import fis_text as fis_text
    from fuzzynsb.formats.fis import parse_fis as parse_fis
    from fuzzynsb.formats.fll import fll_text as fll_text
    from fuzzynsb.formats.fll import parse_fll as parse_fll
    from fuzzynsb.formats.skfuzzy import from_control_system as from_control_system
    from fuzzynsb.formats.skfuzzy import to_control_system as to_control_system

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "EXTENSIONS": "fuzzynsb.formats.dispatch",
    "FORMATS": "fuzzynsb.formats.dispatch",
    "Format": "fuzzynsb.formats.dispatch",
    "design_text": "fuzzynsb.formats.dispatch",
    "format_of": "fuzzynsb.formats.dispatch",
    "load_design": "fuzzynsb.formats.dispatch",
    "load_spec": "fuzzynsb.formats.dispatch",
    "parse_design": "fuzzynsb.formats.dispatch",
    "parse_distance": "fuzzynsb.formats.dispatch",
    "write_design": "fuzzynsb.formats.dispatch",
    "fcl_text": "fuzzynsb.formats.fcl",
    "parse_fcl": "fuzzynsb.formats.fcl",
    "fis_text": "fuzzynsb.formats.fis",
    "parse_fis": "fuzzynsb.formats.fis",
    "fll_text": "fuzzynsb.formats.fll",
    "parse_fll": "fuzzynsb.formats.fll",
    "from_control_system": "fuzzynsb.formats.skfuzzy",
    "to_control_system": "fuzzynsb.formats.skfuzzy",
}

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

__getattr__, __dir__ = lazy_exports("fuzzynsb.formats", _EXPORTS, globals(), __all__)
