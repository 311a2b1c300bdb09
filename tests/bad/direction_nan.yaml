# expect: 6:60: direction \(influence vector r\) entry 1 must be a finite number, not .nan.
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01, direction: [nan, 1]}
