# expect: excitation.ground.dt must be > 0, not -0.01
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: records/tiny.txt, dt: -0.01}
