# expect: inf\.mtx:5:1: .*must be a finite number, not '-inf'
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/inf.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
