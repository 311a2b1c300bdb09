# expect: structure.damping.modal must be >= 0, not -0.05
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
  damping: {modal: -0.05}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
