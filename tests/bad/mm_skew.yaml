# expect: skew\.mtx:1:39: .*the symmetry is 'skew-symmetric'
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/skew.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
