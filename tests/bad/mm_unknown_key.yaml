# expect: mm_unknown_key\.yaml:4:15: unknown key 'matrix_markt' in structure\.stiffness \(did you mean 'matrix_market'\?\)
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_markt: matrices/three.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
