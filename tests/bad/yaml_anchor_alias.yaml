# expect: 4:15: YAML aliases \(\*name\) are not supported in case files: write the value out
structure:
  mass: &m [1.0, 1.0]
  stiffness: *m
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
