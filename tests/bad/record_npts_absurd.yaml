# expect: records/npts_absurd.AT2:4:[0-9]+: NPTS 1000000000 is more than the 100000000 allowed
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/npts_absurd.AT2}
