# expect: structure.damping.matrix entry \(2, 2\) must be a finite number, not '.inf'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
  damping: {matrix: [[1, 0], [0, .inf]]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
