# expect: initial.velocity has 1 entries but the structure has 2
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
initial: {velocity: [1]}
