# expect: records/empty.txt: .*empty file
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/empty.txt, dt: 0.01}
