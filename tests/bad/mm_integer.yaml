# expect: integer\.mtx:1:34: .*the field is 'integer': only real matrices
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/integer.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
