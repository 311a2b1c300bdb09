# expect: 2:8: units must be a mapping of keys, not a value
units: kN
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
