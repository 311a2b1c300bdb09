# expect: unknown key 'gian' in dampers entry 1 \(did you mean 'gain'\?\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gian: 10, L: [1, 0]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
