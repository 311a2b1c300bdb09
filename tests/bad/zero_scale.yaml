# expect: excitation.ground.scale must not be zero
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/tiny.txt, dt: 0.01, scale: 0}
