# expect: unknown record format 'at3' \(did you mean 'at2'\?\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/tiny.txt, format: at3, dt: 0.01}
