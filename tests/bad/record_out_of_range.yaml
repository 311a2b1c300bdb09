# expect: records/huge.txt:2:1: '1e999' is out of the range of a double
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/huge.txt, dt: 0.01}
