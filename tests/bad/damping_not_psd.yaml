# expect: structure.damping.matrix is not positive semidefinite
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
  damping: {matrix: [[1, 0], [0, -1]]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
