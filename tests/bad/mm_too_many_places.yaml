# expect: too_many_places\.mtx:2:1: .*4 entries declared, but a symmetric .* has only 3 places
structure:
  mass: [2.0, 1.0]
  stiffness: {matrix_market: matrices/too_many_places.mtx}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
