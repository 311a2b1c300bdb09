# expect: banner\.mtx:1:1: .*not a Matrix Market file
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/banner.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
