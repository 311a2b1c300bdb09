# expect: damper d1: L entry 2 must be a finite number, not 'inf'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1, inf]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
