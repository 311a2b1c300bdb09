# expect: damper d1: gain must be a number, not '10 kN/cm'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10 kN/cm, L: [1, 0]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
