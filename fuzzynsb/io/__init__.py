"""Input and output, kept out of the mathematics.

Holds YAML reading that remembers each value's line (:mod:`~fuzzynsb.io.yamldoc`), atomic
writes of files and folders (:mod:`~fuzzynsb.io.atomic`) and the terminal progress bar
(:mod:`~fuzzynsb.io.progress`).

May import: the standard library, PyYAML and :mod:`fuzzynsb.errors`; nothing else of fuzzynsb.
"""
