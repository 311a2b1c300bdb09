# expect: no data values in the file
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/comments_only.txt, dt: 0.01}
