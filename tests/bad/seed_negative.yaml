# expect: excitation.synthetic.seed must be a whole number from 0 to 9007199254740991, not -1
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {seed: -1}
