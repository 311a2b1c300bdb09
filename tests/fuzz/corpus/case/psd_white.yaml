structure: {mass: [1.0], stiffness: [[39.5]]}
excitation:
  psd: {model: white, S0: 1.0, cutoff: 100, duration: 20, direction: [1]}
