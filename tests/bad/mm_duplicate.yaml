# expect: duplicate\.mtx:5:1: .*entry \(1, 1\) is given twice: on lines 3 and 5
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/duplicate.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
