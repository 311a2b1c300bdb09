# expect: 4:3: the stiffness matrix is not positive semidefinite \(it has a negative eigenvalue\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[100, -200], [-200, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
