# expect: 6:20: record 'records' not found; tried: .*/records \(a folder\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records, dt: 0.01}
