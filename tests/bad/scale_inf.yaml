# expect: 6:55: excitation.ground.scale must be a finite number, not .\.inf.
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/tiny.txt, dt: 0.01, scale: .inf}
