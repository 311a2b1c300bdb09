# expect: neither an 'excitation' nor an 'initial'
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]

