# expect: records/nan.txt:2:1: 'NaN' is not a finite number \(NaN and Inf are refused\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/nan.txt, dt: 0.01}
