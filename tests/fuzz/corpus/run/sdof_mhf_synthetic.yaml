structure: {mass: 1.0, stiffness: 39.478}
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 29.6, L: [1.0]}
excitation:
  synthetic: {pga: 100, duration: 1, dt: 0.01, seed: 3}
analysis: {duration: 1.5}
