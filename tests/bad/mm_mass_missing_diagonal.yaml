# expect: mass_missing_diagonal\.mtx:2:1: structure\.mass: the mass matrix is not positive definite: 1 of its 3 diagonal
structure:
  mass: {matrix_market: matrices/mass_missing_diagonal.mtx}
  stiffness: [[2, -1, 0], [-1, 2, -1], [0, -1, 1]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
