# expect: 5:.*not symmetric: entry \(2, 1\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100],
              [-90, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

