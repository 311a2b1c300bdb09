# expect: 6:.*not square: row 2 has 1 entries, expected 2
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100],
              [-100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

