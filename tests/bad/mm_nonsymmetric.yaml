# expect: nonsymmetric\.mtx:4:1: structure\.stiffness: the matrix is not symmetric
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/nonsymmetric.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
