# expect: 2:1: structure: missing required key 'stiffness'
structure:
  mass: [1.0]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
