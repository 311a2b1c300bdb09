# expect: 5:6: structure.stiffness must be a list of rows
structure:
  mass: [1.0, 1.0]
  stiffness:
    {a: 1, b: 2}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
