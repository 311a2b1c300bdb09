# expect: out_of_range\.mtx:4:1: .*the row index 3 is out of range \(1 to 2\)
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/out_of_range.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
