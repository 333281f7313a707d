"""One entry point for every design format: chosen by extension, or named.

=========  ====================  ================================================
format     extensions            module
=========  ====================  ================================================
``yaml``   ``.yaml``, ``.yml``   :mod:`fuzzynsb.fuzzy.rules` (fuzzynsb's own)
``fis``    ``.fis``              :mod:`fuzzynsb.formats.fis` (MATLAB)
``fcl``    ``.fcl``              :mod:`fuzzynsb.formats.fcl` (IEC 61131-7)
``fll``    ``.fll``              :mod:`fuzzynsb.formats.fll` (fuzzylite)
=========  ====================  ================================================

A file with any other extension is read as ``rules.yaml``, as before these formats existed.
Every file is read up to the limit of a YAML document
(:data:`~fuzzynsb.io.limits.MAX_DOCUMENT_BYTES`, 16 MiB) and refused beyond it, before it is
parsed.
The desired distance ``d`` (``distance``) overrides the file's own; a ``.fis``, ``.fcl`` or
``.fll`` file has one only in the ``fuzzynsb:`` comment that :func:`write_design` writes.

Examples
--------
>>> format_of("best.fis"), format_of("design.txt"), format_of("x.yaml", "fll")
('fis', 'yaml', 'fll')
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> spec = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
>>> parse_design(design_text(spec, "fcl"), "fcl").centers_exact == spec.centers_exact
True
>>> parse_design(design_text(spec, "fll"), "fll", distance=7.5).distance_exact
Fraction(15, 2)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from fractions import Fraction
from pathlib import Path
from typing import Literal

from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats.fcl import fcl_text, parse_fcl
from fuzzynsb.formats.fis import fis_text, parse_fis
from fuzzynsb.formats.fll import fll_text, parse_fll
from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.spec import RuleSpec, spec_to_yaml
from fuzzynsb.io.atomic import write_text
from fuzzynsb.io.limits import MAX_DOCUMENT_BYTES
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import YamlDocument, load_yaml, parse_yaml_text

__all__ = [
    "EXTENSIONS",
    "FORMATS",
    "Format",
    "design_text",
    "format_of",
    "load_design",
    "load_spec",
    "parse_design",
    "parse_distance",
    "write_design",
]

Format = Literal["yaml", "fis", "fcl", "fll"]
#: The formats, in the order the docs list them.
FORMATS: tuple[Format, ...] = ("yaml", "fis", "fcl", "fll")
#: File extensions and their format.
EXTENSIONS: Mapping[str, Format] = {
    ".yaml": "yaml",
    ".yml": "yaml",
    ".fis": "fis",
    ".fcl": "fcl",
    ".fll": "fll",
}

_PARSERS: dict[str, Callable[..., RuleSpec]] = {
    "fis": parse_fis,
    "fcl": parse_fcl,
    "fll": parse_fll,
}
_WRITERS: dict[str, Callable[[RuleSpec], str]] = {
    "yaml": spec_to_yaml,
    "fis": fis_text,
    "fcl": fcl_text,
    "fll": fll_text,
}


def format_of(path: str | Path, format: str | None = None) -> Format:
    """The format named ``format``, or the one of ``path``'s extension (``yaml`` if unknown)."""
    if format is not None:
        if format not in FORMATS:
            raise RuleFileError(
                f"unknown format {format!r}",
                key="--format",
                expected="one of " + ", ".join(FORMATS),
            )
        return format
    return EXTENSIONS.get(Path(path).suffix.lower(), "yaml")


def parse_distance(value: object, *, key: str = "--distance") -> Fraction:
    """A desired distance ``d > 0``, exactly as written (``10``, ``7.5``, ``"1/3"``)."""
    return Reader().number((key,), value, above=0)


def _distance(value: float | Fraction | str | None) -> Fraction | None:
    return None if value is None else parse_distance(value, key="distance")


def _with_distance(doc: YamlDocument, distance: Fraction | None) -> YamlDocument:
    if distance is None or not isinstance(doc.data, Mapping):
        return doc
    return YamlDocument(
        path=doc.path, data={**doc.data, "distance": distance}, lines=doc.lines, raw=doc.raw
    )


def parse_design(
    text: str,
    format: str,
    *,
    source: str | Path | None = None,
    distance: float | Fraction | str | None = None,
) -> RuleSpec:
    """Validate design ``text`` in ``format`` (``distance`` overrides the file's own)."""
    fmt = format_of(source or "", format)
    distance = _distance(distance)
    if fmt == "yaml":
        doc = parse_yaml_text(text, Path(source or "<string>"), error=RuleFileError)
        return parse_rules(_with_distance(doc, distance), source=source)
    _check_size(len(text), source)
    return _PARSERS[fmt](text, source=source, distance=distance)


def load_spec(
    path: str | Path, *, format: str | None = None, distance: float | Fraction | str | None = None
) -> RuleSpec:
    """Read and validate a design file of any format.

    Raises
    ------
    RuleFileError
        Naming the file, the line and the construct of the first problem.
    """
    fmt = format_of(path, format)
    distance = _distance(distance)
    if fmt == "yaml":
        return parse_rules(_with_distance(load_yaml(path, error=RuleFileError), distance))
    return _PARSERS[fmt](_read(Path(path)), source=Path(path), distance=distance)


def _read(path: Path) -> str:
    """The text of a design file, read up to :data:`~fuzzynsb.io.limits.MAX_DOCUMENT_BYTES`."""
    try:
        with open(path, "rb") as fh:
            blob = fh.read(MAX_DOCUMENT_BYTES + 1)  # bounded: /dev/zero and FIFOs end here
    except FileNotFoundError:
        raise RuleFileError(
            "file not found", file=path, expected="a readable design file"
        ) from None
    except IsADirectoryError:
        raise RuleFileError(
            "is a directory", file=path, expected="a readable design file"
        ) from None
    except (OSError, ValueError) as exc:
        raise RuleFileError(
            f"cannot read file: {exc}", file=path, expected="a readable UTF-8 design file"
        ) from None
    _check_size(len(blob), path)
    try:
        return blob.decode("utf-8-sig")  # a BOM, as Windows editors write it
    except UnicodeDecodeError as exc:
        raise RuleFileError(
            f"cannot read file: {exc}", file=path, expected="a readable UTF-8 design file"
        ) from None


def _check_size(size: int, path: str | Path | None) -> None:
    if size > MAX_DOCUMENT_BYTES:
        raise RuleFileError(
            f"file larger than {MAX_DOCUMENT_BYTES} bytes",
            file=path,
            expected=f"a design file of at most {MAX_DOCUMENT_BYTES // 2**20} MiB",
        )


def load_design(
    path: str | Path, *, format: str | None = None, distance: float | Fraction | str | None = None
) -> Design:
    """Read, validate and compile a design file of any format (see :func:`load_spec`)."""
    return build_design(load_spec(path, format=format, distance=distance))


def design_text(spec: RuleSpec, format: str) -> str:
    """``spec`` written in ``format``."""
    return _WRITERS[format_of("", format)](spec)


def write_design(spec: RuleSpec, path: str | Path, *, format: str | None = None) -> Path:
    """Write ``spec`` atomically to ``path`` in ``format`` (default: by extension)."""
    return write_text(path, design_text(spec, format_of(path, format)))
