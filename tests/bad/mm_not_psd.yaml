# expect: mm_not_psd\.yaml:4:3: the stiffness matrix \(.*not_psd\.mtx\) is not positive semidefinite
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/not_psd.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
