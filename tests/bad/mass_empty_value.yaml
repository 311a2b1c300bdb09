# expect: 3:3: structure: key 'mass' has no value
structure:
  mass:
  stiffness: [[1]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
