"""An independent checker of the statements of a fuzzynsb certificate file.

Usage: ``python proofs/independent_check.py CERT.json`` (``--json`` for the verdicts). Exit 0
every claimed statement it checks holds, 1 one does not, 2 the file cannot be read.

It imports nothing from fuzzynsb: only the standard library (exact ``fractions``). It reads the
exact pieces ``force.pieces`` stored in the file, ``F(u) = (p u + q)/(r u + s)`` on
``[lo, hi]`` and constant beyond, and re-checks the conditions of ``docs/certificate.rst``
(statements ``radius`` and ``entry``) and ``docs/eventual.rst`` (``eventual``, and
``equilibria``: multiplier cells by diagonal dominance, exhaustion cells by brute force over
every count vector) with its own polynomial arithmetic and Sturm sequences. What it takes on
trust, and ``fuzzynsb check`` checks: that the pieces are the design's (or a lower envelope of
it, Lemma E), and the V-based bound B where the bootstrap starts from it. Cells proved in the
banded model are reported ``not-checked``.
"""

from __future__ import annotations

import bisect
import itertools
import json
import math
import sys
from fractions import Fraction as Q

# ------------------------------------------------------------------ polynomials, low degree first


def trim(p):
    p = list(p)
    while len(p) > 1 and p[-1] == 0:
        p.pop()
    return p or [Q(0)]


def add(a, b):
    n = max(len(a), len(b))
    return trim([(a[i] if i < len(a) else 0) + (b[i] if i < len(b) else 0) for i in range(n)])


def mul(a, b):
    out = [Q(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return trim(out)


def scale(a, c):
    return trim([c * x for x in a])


def value(p, x):
    v = Q(0)
    for c in reversed(p):
        v = v * x + c
    return v


def rem(a, b):
    a = list(a)
    while len(a) >= len(b) and any(a):
        f = a[-1] / b[-1]
        k = len(a) - len(b)
        for i, c in enumerate(b):
            a[i + k] -= f * c
        a.pop()
    return trim(a)


def changes(seq, x):
    signs = [v for v in (value(p, x) for p in seq) if v != 0]
    return sum(1 for a, b in itertools.pairwise(signs) if (a > 0) != (b > 0))


def positive(p, lo, hi):
    """p > 0 on [lo, hi]: positive at both ends and no root between (Sturm's theorem)."""
    p = trim(p)
    if value(p, lo) <= 0 or value(p, hi) <= 0:
        return False
    if len(p) == 1 or lo == hi:
        return True
    seq = [p, trim([i * c for i, c in enumerate(p)][1:])]
    while len(seq[-1]) > 1 or seq[-1][0] != 0:
        r = scale(rem(seq[-2], seq[-1]), Q(-1))
        if r == [0]:
            break
        seq.append(r)
    return changes(seq, lo) == changes(seq, hi)


# ------------------------------------------------------------------ the force


def force_of(doc):
    """Pieces (lo, hi, num, den) in u, validated; d; F at both ends of the universe."""
    d = Q(doc["force"]["distance"])
    rows = [[Q(x) for x in row] for row in doc["force"]["pieces"]]
    if d <= 0 or not rows:
        raise ValueError("force: d > 0 and at least one piece")
    pieces = []
    for k, (lo, hi, p, q, r, s) in enumerate(rows):
        if not lo < hi or r * lo + s <= 0 or r * hi + s <= 0:
            raise ValueError(f"force: piece {k}: lo < hi and a positive denominator")
        pieces.append((lo, hi, trim([q, p]), trim([s, r])))
        if k:
            prev = pieces[k - 1]
            if prev[1] != lo or value_f(prev[2], prev[3], lo) != value_f([q, p], [s, r], lo):
                raise ValueError(f"force: pieces {k - 1}, {k} contiguous and continuous")
    return pieces, d


def value_f(num, den, x):
    return value(num, x) / value(den, x)


def extended(pieces, d):
    """F(u) for u >= -d: constant below the universe, the pieces, constant above (hi None)."""
    f_lo = value_f(pieces[0][2], pieces[0][3], pieces[0][0])
    f_hi = value_f(pieces[-1][2], pieces[-1][3], pieces[-1][1])
    out = [(-d, pieces[0][0], [f_lo], [Q(1)])] if -d < pieces[0][0] else []
    out += [(max(lo, -d), hi, n, m) for lo, hi, n, m in pieces if hi > -d]
    out.append((max(pieces[-1][1], -d), None, [f_hi], [Q(1)]))
    return out, f_hi


# ------------------------------------------------------------------ R* (docs/certificate.rst)


def radius_failure(c, doc, pieces, d):
    """The first failed condition of one radius certificate, or None."""
    if c["status"] != "proved" or not c["cells"] or c["bound_exact"] is None:
        return "status, cells, bound"
    n, dim = c["robots"], c["dim"]
    if n != doc["robots"] or dim != doc["dim"] or n < 2:
        return "size"
    cells = [
        (
            Q(x["r_lo"]),
            None if x["r_hi"] is None else Q(x["r_hi"]),
            Q(x["alpha"]),
            Q(x["kappa"]),
            Q(x["margin"]),
        )
        for x in c["cells"]
    ]
    bound = Q(c["bound_exact"])
    if cells[0][0] != bound or bound <= 0 or c["bound"] is None or Q(c["bound"]) < bound:
        return "cover: start at the bound"
    if any(b is not None and not a < b for a, b, *_ in cells) or cells[-1][1] is not None:
        return "cover: cells"
    if any(x[1] != y[0] for x, y in itertools.pairwise(cells)):
        return "cover: contiguous"
    if c["tail_from"] is None or Q(c["tail_from"]) != cells[-1][0]:
        return "cover: tail_from"
    if c["inward_speed"] is not None and Q(c["inward_speed"]) != min(x[4] for x in cells):
        return "cover: inward_speed"
    ups, f_hi = extended(pieces, d)
    for k, (ra, rb, al, ka, mu) in enumerate(cells):
        if not (al < 0 <= ka and mu == (n - 1) * al + n * ka and mu > 0):
            return f"cell {k}: signs and margin"
        top = 2 * ra - d
        for lo, hi, num, den in ups:
            t = top if hi is None else min(hi, top)
            shift = [d, Q(1)]
            i_poly = add(num, scale(mul([al + ka * d / ra, ka / ra], den), Q(-1)))
            ii_extra = [2 * ra * al + ka * d * d / ra, 2 * ka * d / ra, ka / ra]
            ii_poly = add(mul(shift, num), scale(mul(ii_extra, den), Q(-1)))
            if lo <= t and not positive(i_poly, lo, t):
                return f"cell {k}: (i)"
            if lo <= t and dim >= 2 and not positive(ii_poly, lo, t):
                return f"cell {k}: (ii)"
            iii = add(num, scale(den, -(al + 2 * ka)))
            lo3 = max(lo, top)
            if rb is not None:
                hi3 = 2 * rb - d if hi is None else min(hi, 2 * rb - d)
                if lo3 <= hi3 and not positive(iii, lo3, hi3):
                    return f"cell {k}: (iii)"
            elif hi is None:
                if not f_hi - al - 2 * ka > 0:
                    return f"cell {k}: (iii) saturated"
            elif lo3 <= hi and not positive(iii, lo3, hi):
                return f"cell {k}: (iii)"
    return None


# ------------------------------------------------------------------ eventual (docs/eventual.rst)


def segments(pieces, d):
    """F(s - d) = num(s)/den(s) on [lo, hi] for s >= 0 (hi None: unbounded)."""
    out = []
    lo0 = pieces[0][0]
    if lo0 + d > 0:
        out.append((Q(0), lo0 + d, [value_f(pieces[0][2], pieces[0][3], lo0)], [Q(1)]))
    for lo, hi, num, den in pieces:
        a, b = max(lo + d, Q(0)), hi + d
        if b > a:  # substitute u = s - d
            out.append((a, b, _shift(num, -d), _shift(den, -d)))
    last = pieces[-1]
    out.append((max(last[1] + d, Q(0)), None, [value_f(last[2], last[3], last[1])], [Q(1)]))
    return out


def _shift(p, c):
    """p(s + c) for a polynomial of degree <= 1."""
    return trim([p[0] + (p[1] * c if len(p) > 1 else 0), *(p[1:2])])


def eventual_failure(e, start_radius, vb, pieces, d, n):
    """The first failed condition of the eventual certificate, or None."""
    if e["start"] is None or e["bound"] is None or not e["stages"] or e["robots"] != n:
        return "start"
    r0 = Q(e["start"])
    if start_radius is not None:
        if start_radius != r0:
            return "start"
    elif vb is None or not (r0 > 0 and r0 * r0 > vb):
        return "start"
    segs = segments(pieces, d)
    r_prev = r0
    for k, st in enumerate(e["stages"]):
        span, a, b, wb = (Q(x) for x in st["w"])
        r_from, r_to = Q(st["r_from"]), Q(st["r_to"])
        if r_from != r_prev:
            return f"stage {k}: chain"
        if span != 2 * r_from or a <= 0 or b <= 0 or wb != b * (n - 1) / (2 * a):
            return f"stage {k}: W step numbers"
        for lo, hi, num, den in segs:
            top = span if hi is None else min(hi, span)
            w = add(mul([b, Q(0), -a], den), mul([Q(0), Q(1)], num))
            if top > lo and not positive(w, lo, top):
                return f"stage {k}: W step inequality"
        cells = sorted(([Q(x) for x in c["line"]], c["parts"]) for c in st["cells"])
        r_prev = r_to
        if not cells:
            if r_to != r_from:
                return f"stage {k}: cover"
            continue
        if cells[0][0][0] != r_to or cells[-1][0][1] != r_from:
            return f"stage {k}: cover"
        if any(x[0][1] != y[0][0] for x, y in itertools.pairwise(cells)):
            return f"stage {k}: cover"
        for j, (line, parts) in enumerate(cells):
            bad = cell_failure(line, parts, segs, n, wb)
            if bad:
                return f"stage {k}, cell {j}: {bad}"
    last = e["stages"][-1]
    bound = Q(e["bound"])
    if not (bound > 0 and (bound >= Q(last["r_to"]) or bound * bound >= Q(last["w"][3]))):
        return "final bound"
    return None


def cell_failure(line, parts, segs, n, wb):
    ra, rb, al, ka, la, c = line
    if not (0 < ra < rb) or la < 0:
        return "shape"
    for r in (ra, rb):
        if (n - 1) * al + n * ka * r - la * (wb - c * c + n * (c - r) ** 2) <= 0:
            return "Phi"
    parts = sorted((Q(p[0]), Q(p[1]), p[2]) for p in parts)
    if not parts or parts[0][0] != 0 or parts[-1][1] != 2 * rb:
        return "part cover"
    if any(x[1] != y[0] for x, y in itertools.pairwise(parts)):
        return "part cover"
    rho = 2 * rb
    k = ka + 2 * la * c
    for lo, hi, kind in parts:
        seg = [sg for sg in segs if sg[0] <= lo and (sg[1] is None or hi <= sg[1])]
        if not lo < hi or not seg or kind not in ("left", "right", "vertex"):
            return "part"
        _, _, num, den = seg[0]
        right_end = add(num, mul([-al + la * c * c, -ka - 2 * la * c, la], den))
        left = [-al + la * c * c, Q(0), -ka / rho - 2 * la * c / rho, Q(0), la / rho**2]
        left_end = add(scale(mul([Q(0), Q(1)], num), 1 / rho), mul(left, den))
        if kind == "right":
            cond = add(mul([Q(0), k, -2 * la], den), scale(num, Q(-1)))
        elif kind == "left":
            cond = add(num, mul([Q(0), -k, Q(0), la / rb], den))
        else:
            inner = add(num, mul([Q(0), -k], den))
            vertex = mul([Q(0), Q(0), 4 * la * (la * c * c - al)], mul(den, den))
            cond = add(vertex, scale(mul(inner, inner), Q(-1)))
        if not positive(right_end, lo, hi) or not positive(left_end, lo, hi):
            return "minorant ends"
        if la != 0 and not positive(cond, lo, hi):
            return f"minorant {kind}"
    return None


# ------------------------------------------------------------------ equilibria (docs/eventual.rst)
# The window model of a cell, as "A bound over equilibria" defines it: the same sub-interval grid
# (width w/2) and the same outward rounding of the lateral room, since the multipliers were
# fitted to exactly these numbers. Exhaustion cells are re-decided by brute force over every
# count vector (the node budget of the search is not used).


def force_min(pieces, d, s1, s2):
    """Exact min of F(s - d) over [s1, s2]: at an end or a breakpoint (pieces are monotone)."""
    us = {s1 - d, s2 - d} | {b for pc in pieces for b in pc[:2] if s1 - d < b < s2 - d}
    return min(force_at(pieces, u) for u in us)


def force_at(pieces, u):
    lo, hi = pieces[0][0], pieces[-1][1]
    u = min(max(u, lo), hi)
    pc = next(pc for pc in pieces if u <= pc[1])
    return value_f(pc[2], pc[3], u)


def sqrt_up(x):
    r = Q(math.sqrt(float(x)) * (1 + 1e-12)).limit_denominator(10**12)
    while r * r <= x:
        r = r * (1 + Q(1, 10**9))
    return r


def pair_bounds(pieces, d, r_hi, w, line):
    """C[b, c]: a lower bound of the cut term of a pair in windows b < c (Lemma T)."""
    top = 2 * r_hi
    k_max = math.ceil(top / w)
    lo = [Q(0)] + [(c - 1) * w for c in range(1, k_max + 1)]
    hi = [Q(0)] + [min(c * w, top) for c in range(1, k_max + 1)]
    room = []
    for a, b in zip(lo, hi, strict=True):
        x = min(max(r_hi, a), b)
        room.append(sqrt_up(x * (top - x)) if x * (top - x) > 0 else Q(0))
    grid = sorted({min(w / 2 * k, top) for k in range(2 * k_max + 1)})
    squares = [x * x for x in grid]
    subs = list(itertools.pairwise(grid))
    f_low = [force_min(pieces, d, a, b) for a, b in subs]
    g_low = [
        f / b if f >= 0 else f / a if a > 0 else f for (a, b), f in zip(subs, f_low, strict=True)
    ]
    out = {}
    for b in range(k_max + 1):
        for c in range(b + 1, k_max + 1):
            p, q = max(lo[c] - hi[b], Q(0)), min(hi[c] - lo[b], top)
            if line:
                out[b, c] = force_min(pieces, d, p, q)
                continue
            k = min(bisect.bisect_right(squares, p * p) - 1, len(f_low) - 1)
            end = bisect.bisect_left(squares, q * q + (room[b] + room[c]) ** 2)
            last = min(max(end, k + 1), len(f_low))
            fm, gm = min(f_low[k:last]), min(g_low[k:last])
            out[b, c] = max(min(Q(0), fm), min(p * gm, q * gm)) if p > 0 else min(Q(0), fm)
    return out, k_max


def multipliers_failure(cell, C, k_max, n, r_lo, r_hi, w):
    lam, tau, kap = ([Q(x) for x in cell[key]] for key in ("lam", "tau", "kappa"))
    gram = [[Q(x) for x in row] for row in cell["gram"]]
    m = k_max + 1
    if len(lam) != k_max or len(tau) != m or len(kap) != m or len(gram) != m:
        return "sizes"
    if any(len(row) != len(gram[0]) for row in gram):
        return "sizes"
    if any(x < 0 for x in lam) or any(x < 0 for x in tau) or not Q(cell["margin"]) > 0:
        return "signs"
    prefix = [Q(0), *itertools.accumulate(lam)]
    l_row = [-r_lo, *(min(c * w, 2 * r_hi) for c in range(1, m))]
    h_row = [Q(-(n - 1), n), *([Q(1)] * (m - 1))]
    W = [[Q(0)] * m for _ in range(m)]
    for i in range(m):
        for j in range(i, m):
            x = Q(0)
            if i < j:
                x = C[i, j] / (2 * n if i == 0 else 2) * (prefix[j] - prefix[i])
            x -= (tau[i] * l_row[j] + l_row[i] * tau[j]) / 2
            x -= (kap[i] * h_row[j] + h_row[i] * kap[j]) / 2
            x -= sum((a * b for a, b in zip(gram[i], gram[j], strict=True)), Q(0))
            W[i][j] = W[j][i] = x
    W[0][0] -= Q(cell["margin"])
    for i in range(m):
        if W[i][i] < sum(-W[i][j] for j in range(m) if j != i and W[i][j] < 0):
            return f"dominance, row {i}"
    return None


def enumeration_failure(C, k_max, n, r_lo, r_hi, w):
    """A count vector (windows of the n - 1 other robots) that satisfies the model, or None."""
    depth = [Q(0), *(min(c * w, 2 * r_hi) for c in range(1, k_max + 1))]
    for combo in itertools.combinations_with_replacement(range(1, k_max + 1), n - 1):
        if sum(depth[c] for c in combo) < n * r_lo:
            continue
        counts = {0: 1}
        for c in combo:
            counts[c] = counts.get(c, 0) + 1
        occ = sorted(counts)
        if all(
            sum(C[b, c] * counts[b] * counts[c] for b in occ[: i + 1] for c in occ[i + 1 :]) <= 0
            for i in range(len(occ) - 1)
        ):
            return f"the counts {combo} satisfy the model"
    return None


def equilibria_failure(e, doc, ev_bound, pieces, d):
    n = doc["robots"]
    if e["bound"] is None or e["robots"] != n or e["line"] != (doc["dim"] == 1):
        return "status, size"
    if ev_bound is None or Q(e["top"]) < ev_bound:
        return "start: the eventual statement is not valid or above top"
    cells = e["cells"]
    ends = [(Q(c["r_lo"]), Q(c["r_hi"])) for c in cells]
    if not cells or ends[0][0] != Q(e["bound"]) or ends[-1][1] < Q(e["top"]):
        return "cell cover"
    if any(x[1] != y[0] for x, y in itertools.pairwise(ends)):
        return "cell cover"
    for k, (cell, (r_lo, r_hi)) in enumerate(zip(cells, ends, strict=True)):
        w = Q(cell["width"])
        if not (0 < r_lo <= r_hi and w > 0):
            return f"cell {k}: shape"
        if cell["method"] == "bands":
            return "unchecked: a banded cell"
        C, k_max = pair_bounds(pieces, d, r_hi, w, e["line"])
        if cell["method"] == "multipliers":
            bad = multipliers_failure(cell, C, k_max, n, r_lo, r_hi, w)
        else:
            bad = enumeration_failure(C, k_max, n, r_lo, r_hi, w)
        if bad:
            return f"cell {k}: {bad}"
    return None


# ------------------------------------------------------------------ the file


def check(doc):
    """{statement: (status, first failure or None)} for radius, entry, eventual, equilibria."""
    pieces, d = force_of(doc)
    st = doc["statements"]
    out = {}
    rad = st["radius"]["certificate"]
    if rad["status"] == "proved":
        bad = radius_failure(rad, doc, pieces, d)
        out["radius"] = ("invalid", bad) if bad else ("valid", None)
    else:
        out["radius"] = ("not-claimed", None)
    entry = st["entry"]
    if entry is not None and entry["certificate"]["status"] == "proved":
        bad = radius_failure(entry["certificate"], doc, pieces, d)
        out["entry"] = ("invalid", bad) if bad else ("valid", None)
    else:
        out["entry"] = ("not-claimed", None)
    ev = st["eventual"]["certificate"]
    if ev["status"] != "proved":
        out["eventual"] = ("not-claimed", None)
    elif st["eventual"]["start"] == "radius" and out["radius"][0] != "valid":
        out["eventual"] = ("invalid", "start: the radius statement is not valid")
    else:
        v = st["vbound"]["certificate"]
        start_r = Q(rad["bound_exact"]) if st["eventual"]["start"] == "radius" else None
        vb = None
        if start_r is None and v["status"] == "proved" and v["robots"] == doc["robots"]:
            vb = Q(v["bound_sum_sq"])
        bad = eventual_failure(ev, start_r, vb, pieces, d, doc["robots"])
        out["eventual"] = ("invalid", bad) if bad else ("valid", None)
    eq = st["equilibria"]
    if eq is not None and eq["certificate"]["status"] == "proved":
        ev_bound = Q(ev["bound"]) if out["eventual"][0] == "valid" else None
        bad = equilibria_failure(eq["certificate"], doc, ev_bound, pieces, d)
        status = "not-checked" if bad and bad.startswith("unchecked") else "invalid"
        out["equilibria"] = (status, bad) if bad else ("valid", None)
    else:
        out["equilibria"] = ("not-claimed", None)
    return out


def main(argv):
    try:
        with open(argv[0], encoding="utf-8") as fh:
            verdicts = check(json.load(fh))
    except (OSError, ValueError, KeyError, TypeError, IndexError, ZeroDivisionError) as exc:
        print(f"{argv[0]}: cannot check: {exc!r}", file=sys.stderr)
        return 2
    if "--json" in argv:
        print(json.dumps({k: {"status": s, "failure": f} for k, (s, f) in verdicts.items()}))
    else:
        for k, (s, f) in verdicts.items():
            print(f"{k:<11} {s}" + (f" ({f})" if f else ""))
    claimed = [s for s, _ in verdicts.values() if s not in ("not-claimed", "not-checked")]
    return 0 if claimed and all(s == "valid" for s in claimed) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
