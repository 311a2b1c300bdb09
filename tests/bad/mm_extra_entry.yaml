# expect: extra_entry\.mtx:5:1: .*more entries than the 2 the size line \(line 2\) declares
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/extra_entry.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
