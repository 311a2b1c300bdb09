# expect: mm_missing_file\.yaml:4:30: structure\.stiffness\.matrix_market: cannot read the Matrix Market file '.*no_such_file\.mtx'
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/no_such_file.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
