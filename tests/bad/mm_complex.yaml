# expect: complex\.mtx:1:29: .*the field is 'complex': only real matrices
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/complex.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
