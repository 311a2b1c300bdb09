# expect: structure.damping.modal has 3 entries but the structure has 2
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
  damping: {modal: [0.01, 0.02, 0.03]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
