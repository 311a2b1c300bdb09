# expect: 8:[0-9]+: synthetic: duration / dt = 1e\+08 samples is more than the 4194304 allowed
structure:
  mass: [1.0, 1.0]
  stiffness: [[100, -100], [-100, 100]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1, 0]}
excitation:
  synthetic: {pga: 100, duration: 999911}
