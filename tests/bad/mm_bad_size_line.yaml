# expect: bad_size_line\.mtx:3:3: structure\.stiffness: the number of columns must be a whole number
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/bad_size_line.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
