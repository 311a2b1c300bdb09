# expect: excitation.synthetic: duration / dt = 1e\+09 samples is too many \(at most 1e8\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {duration: 1e7, dt: 0.01}
