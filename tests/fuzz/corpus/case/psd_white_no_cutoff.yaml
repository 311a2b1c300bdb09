# expect: 6:3: excitation.psd: the white model needs 'cutoff'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: white, S0: 1, duration: 9}
