# expect: 6:39: excitation.psd.S0 must be > 0, not -1
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: white, cutoff: 50, S0: -1, duration: 9}
