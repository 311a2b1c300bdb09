# expect: excitation.synthetic.dt must be > 0, not 0
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {dt: 0}
