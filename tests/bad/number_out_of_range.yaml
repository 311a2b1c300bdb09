# expect: structure.mass entry 2 must be a finite number, not '1e400' \(out of range\)
structure:
  mass: [1.0, 1e400]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
