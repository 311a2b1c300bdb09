# expect: not_square\.mtx:2:1: .*2 x 3: it must be square
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/not_square.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
