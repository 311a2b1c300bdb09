# expect: must be a finite number, not '.nan'
structure:
  mass: [1.0]
  stiffness: [[.nan]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

