# expect: 6:41: damper d1: gain must be a finite number, not .\.NaN.
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: .NaN, L: [1, 0]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
