# expect: damper d1: count must be a whole number from 1 to 1000000000, not 1.5
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1, 0], count: 1.5}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
