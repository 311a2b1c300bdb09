# expect: 6:20: excitation.synthetic.pga must be a number, not 'Infinity'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: Infinity}
