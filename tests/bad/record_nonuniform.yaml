# expect: records/nonuniform.txt:4:1: time 0.035[0-9]*: the step 0.015[0-9]* departs from 0.01 \(the first step\) by more than 1e-06 relative
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/nonuniform.txt}
