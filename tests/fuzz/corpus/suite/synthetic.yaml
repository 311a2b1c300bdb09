case: c.yaml
records:
  - {synthetic: {seed: 1}}
  - {synthetic: {model: clough-penzien, pga: 100, duration: 5, dt: 0.01, seed: 2, omega_g: 15, zeta_g: 0.6, omega_f: 1.5, zeta_f: 0.6, t_rise: 1, t_strong: 2, decay: 0.3}}
baseline: none
