# expect: records/dt.AT2:4:[0-9]+: dt 0.01 was given but the header has DT 0.02
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/dt.AT2, dt: 0.01}
