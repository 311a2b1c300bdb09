# expect: singular at W = 0
structure:
  mass: [1.0, 1.0]
  stiffness: [[100, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

