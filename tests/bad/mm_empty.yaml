# expect: empty\.mtx:1:1: .*the file is empty
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/empty.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
