# expect: records/npts_excess.AT2:4:[0-9]+: the header states NPTS = 4 but the file holds 6 values
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/npts_excess.AT2}
