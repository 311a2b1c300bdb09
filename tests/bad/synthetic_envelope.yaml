# expect: 6:32: excitation.synthetic.envelope must be none or default, not 'flat'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {S0: 2, envelope: flat}
