# expect: records/text.txt:3:1: not a number: 'oops'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/text.txt, dt: 0.01}
