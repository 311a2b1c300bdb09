# expect: pattern\.mtx:1:34: .*the field is 'pattern': only real matrices
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/pattern.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
