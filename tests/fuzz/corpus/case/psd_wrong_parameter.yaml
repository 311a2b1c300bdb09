# expect: 6:63: excitation.psd.omega_f is not a parameter of the kanai-tajimi model
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: kanai-tajimi, S0: 1, omega_g: 15, zeta_g: 0.6, omega_f: 1, duration: 9}
