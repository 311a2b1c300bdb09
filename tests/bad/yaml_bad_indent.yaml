# expect: YAML syntax error: 
structure:
  mass: [1.0]
 stiffness: [[1]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
