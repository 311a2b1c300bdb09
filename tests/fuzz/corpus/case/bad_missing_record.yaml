# expect: record 'no_such_record.at2' not found; tried: 
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: no_such_record.at2, dt: 0.01}
