# expect: 5:29: initial.displacement entry 2 must be a finite number, not .-.inf.
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
initial: {displacement: [1, -.inf]}
