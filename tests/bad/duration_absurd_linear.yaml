# expect: 7:1: duration / dt = 1e\+11 samples is more than the 33554432 supported
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
analysis: {duration: 1e9}
