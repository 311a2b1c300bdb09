# expect: records/truncated.AT2:[0-9]+:[0-9]+: the header states NPTS = 8 but the file holds 6 values \(truncated\?\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/truncated.AT2}
