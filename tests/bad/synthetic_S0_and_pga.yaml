# expect: 6:25: excitation.synthetic: give S0 or pga, not both
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, S0: 2, model: kanai-tajimi}
