# expect: damper d1: missing required key 'gain'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: reid, mu: 0.2, L: [1, 0]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
