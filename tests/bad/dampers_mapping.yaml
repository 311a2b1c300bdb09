# expect: dampers must be a list of dampers
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers: {name: d1}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
