structure: {mass: [1.0], stiffness: [[39.5]]}
excitation:
  psd: {model: clough-penzien, S0: 1, omega_g: 15, zeta_g: 0.6, omega_f: 1.5, zeta_f: 0.6, duration: 9}
