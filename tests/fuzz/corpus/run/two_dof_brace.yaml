structure:
  mass: [[2.0, 0.1], [0.1, 1.0]]
  stiffness: [[300, -100], [-100, 100]]
  damping: {matrix: [[0.2, 0], [0, 0.1]]}
dampers:
  - {name: br, law: mhf, mu: 0.1, gain: 50, L: [1, 0], brace_stiffness: 50, tau: 0.02}
  - {name: co, law: coulomb, mu: 0.2, gain: 5, L: [-1, 1]}
initial: {displacement: [1, -1], velocity: [0, 3]}
analysis: {duration: 1, dt: 0.001}
