# expect: unknown key 'stifness' in structure \(did you mean 'stiffness'\?\)
structure:
  mass: [1.0]
  stifness: [[1]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

