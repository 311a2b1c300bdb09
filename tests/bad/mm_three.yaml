# expect: three\.mtx:2:1: .*3 x 3 but the structure has 2 degrees of freedom
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/three.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
