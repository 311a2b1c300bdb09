# expect: 6:76: unknown key 'omegag' in excitation.psd \(did you mean 'omega_g'\?\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: kanai-tajimi, S0: 1, omega_g: 15, zeta_g: 0.6, duration: 9, omegag: 3}
