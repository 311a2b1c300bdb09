# expect: excitation.ground: missing required key 'record'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {dt: 0.01}
