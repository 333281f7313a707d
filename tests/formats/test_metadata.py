"""The fuzzynsb: comment of written files: what is read, and what a stale entry does not do."""

from __future__ import annotations

from fractions import Fraction

from fuzzynsb.formats.metadata import read_metadata


def test_exact_entries_apply_only_to_the_decimal_they_name() -> None:
    """An exact rational applies only where its float is the written decimal: 1/3 is not 0.2
    (a stale entry, left after the number was edited, never applies)."""
    got = read_metadata("fuzzynsb: distance=10 exact=0.2:1/3,0.3333333333333333:1/3")
    assert got.distance == 10
    assert got.exact == {"0.3333333333333333": Fraction(1, 3)}
    assert read_metadata("fuzzynsb: exact=0.2:1/5").exact == {"0.2": Fraction(1, 5)}
