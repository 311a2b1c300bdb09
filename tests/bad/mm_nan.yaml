# expect: nan\.mtx:4:5: .*must be a finite number, not 'NaN'
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/nan.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
