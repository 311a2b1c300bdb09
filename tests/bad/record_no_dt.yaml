# expect: does not state the sample step: give dt
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/tiny.txt}
