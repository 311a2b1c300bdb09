# expect: 6:3: excitation.synthetic: the white model needs 'S0'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {model: white, cutoff: 50}
