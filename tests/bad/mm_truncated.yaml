# expect: truncated\.mtx:4:1: .*ends after 2 of the 3 entries .*truncated
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/truncated.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
