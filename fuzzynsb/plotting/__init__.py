"""Every figure the toolkit draws, with matplotlib's object API (no ``pyplot`` state).

May import: everything below it (up to :mod:`fuzzynsb.experiments`, for the result types it
draws), numpy, matplotlib, Pillow.
"""
