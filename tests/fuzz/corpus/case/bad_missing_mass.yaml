# expect: missing required key 'mass'
structure:
  stiffness: [[1]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

