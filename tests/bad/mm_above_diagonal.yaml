# expect: above_diagonal\.mtx:4:1: structure\.stiffness: entry \(1, 2\) is above the diagonal
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/above_diagonal.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
