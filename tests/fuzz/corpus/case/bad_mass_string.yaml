# expect: 4:10: structure.mass entry 1 must be a number, not 'heavy'
units: {force: kN, length: cm, time: s}
structure:
  mass: [heavy, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

