# expect: text_after\.mtx:4:10: .*text after the entry's value
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/text_after.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
