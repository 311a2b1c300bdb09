# expect: records/ragged.csv:3:1: 3 values on this line but 2 on line 2
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/ragged.csv}
