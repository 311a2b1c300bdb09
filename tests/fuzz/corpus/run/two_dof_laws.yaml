units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
  damping: {rayleigh: {mass: 0.1, stiffness: 0.001}}
dampers:
  - {name: a, law: mhf, mu: 0.2, gain: 10, L: {1: 1.0}}
  - {name: b, law: reid, mu: 0.3, gain: 20, L: [-1, 1], count: 2}
  - {name: c, law: viscous, gain: 0.5, L: [0, 1]}
  - {name: e, law: off, L: [1, 1]}
  - {name: f, law: mhf, mu: 0.2, gain: 10, L: {1: 2.0}}
excitation:
  synthetic: {model: clough-penzien, pga: 300, duration: 1, dt: 0.005}
analysis: {duration: 1, linearization: viscous, pad: 0.5}
