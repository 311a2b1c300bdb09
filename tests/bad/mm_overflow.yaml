# expect: overflow\.mtx:3:5: .*'1e400' is out of range
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/overflow.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
