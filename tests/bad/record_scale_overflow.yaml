# expect: records/big_values.txt:1:1: value 1.0000000000000001e\+300 times scale 1.0000000000000001e\+300 overflows
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/big_values.txt, dt: 0.01, scale: 1e300}
