# expect: 3:.*mass matrix is not positive definite
structure:
  mass: [[1.0, 2.0], [2.0, 1.0]]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

