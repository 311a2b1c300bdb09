# expect: initial.displacement has 3 entries but the structure has 2
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
initial: {displacement: [1, 2, 3]}
