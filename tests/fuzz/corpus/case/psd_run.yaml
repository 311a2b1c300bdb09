# expect: 5:1: excitation.psd is a stationary process, not a time history: use mhf rvt
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: white, cutoff: 50, S0: 1, duration: 9}
