# expect: nonsymmetric\.mtx:4:1: structure\.damping\.matrix: the matrix is not symmetric: entry \(2, 1\)
structure:
  mass: [2.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
  damping: {matrix: {matrix_market: matrices/nonsymmetric.mtx}}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
