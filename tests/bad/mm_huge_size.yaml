# expect: huge_size\.mtx:2:1: .*2000000 x 2000000: at most 20000 rows
# limit-mb: 400
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/huge_size.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
