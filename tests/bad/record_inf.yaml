# expect: records/inf.csv:3:6: '-Inf' is not a finite number \(NaN and Inf are refused\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/inf.csv}
