# expect: huge_count\.mtx:3:1: .*ends after 1 of the 399999999 entries .*truncated
# limit-mb: 400
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/huge_count.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
