excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
spectrum:
  periods: [0.5, 1]
  law: coulomb
  slip_ratio: 0.1
  duration: 3
