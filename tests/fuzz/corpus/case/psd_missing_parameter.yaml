# expect: 6:3: excitation.psd: the clough-penzien model needs 'omega_f'
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: clough-penzien, S0: 1, omega_g: 15, zeta_g: 0.6, duration: 9}
