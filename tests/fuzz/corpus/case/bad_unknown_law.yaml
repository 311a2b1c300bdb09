# expect: unknown law 'mfh' \(did you mean 'mhf'\?\)
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: mfh, mu: 0.2, gain: 10, L: [1, 0]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

