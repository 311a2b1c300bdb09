# expect: unknown key 'dampres' in the case file \(did you mean 'dampers'\?\)
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampres: []
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

