# expect: damper d1: brace_stiffness must be > 0, not 0
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1, 0], brace_stiffness: 0}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
