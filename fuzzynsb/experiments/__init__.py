"""The paper's experiments re-run: Table 1 and the data behind Figures 5–7 (no I/O, no plots).

May import: everything below it (up to :mod:`fuzzynsb.optimize`), numpy.
"""
