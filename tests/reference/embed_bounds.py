#!/usr/bin/env python3
"""Acceptance range of the embed example's ctest (examples.embed): 200 pellets of Table IV.2
dropped 10 times from 8 m. The expected cumulative broken fraction after impact 10 is the exact
value of pellets_values.hpp (pellets_reference.py, SPEC §12 IV.2); the count is binomial, and the
range keeps it with two-sided probability >= 1 - 1e-4 (scipy.stats.binom).

Run: /usr/bin/python3 tests/reference/embed_bounds.py
"""
import re
from pathlib import Path

from scipy import stats

N, IMPACT, HEIGHT, ALPHA = 200, 10, 8.0, 1e-4

text = (Path(__file__).parent / "pellets_values.hpp").read_text()
row = re.search(r"\{%s, [^,]+, \{([^}]*)\}\}" % re.escape(repr(HEIGHT)), text).group(1)
p = float(row.split(",")[IMPACT - 1])
low = int(stats.binom.ppf(ALPHA / 2, N, p))
high = int(stats.binom.isf(ALPHA / 2, N, p))
outside = stats.binom.cdf(low - 1, N, p) + stats.binom.sf(high, N, p)
assert outside <= ALPHA
print(f"p = {p:.6f}: broken after impact {IMPACT} of {N} in [{low}, {high}] "
      f"(P(outside) = {outside:.2g})")
