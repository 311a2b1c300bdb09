# expect: 7:1: the case file holds more than one YAML document \(a second one starts here\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
---
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
