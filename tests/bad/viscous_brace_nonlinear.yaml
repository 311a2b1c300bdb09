# expect: 6:1: damper d1: a viscous damper with a flexible connector \(a Maxwell element\) is not supported
# method: nonlinear
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
dampers:
  - {name: d1, law: viscous, gain: 10, L: [1, 0], brace_stiffness: 100}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
