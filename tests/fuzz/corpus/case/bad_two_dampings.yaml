# expect: exactly one of 'modal', 'rayleigh' or 'matrix'
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
  damping: {modal: 0.02, rayleigh: {mass: 0.1}}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}

