# expect: chain_negative\.yaml:3:45: structure\.chain\.stiffnesses entry 2 must be > 0
structure:
  chain: {masses: [2.0, 1.0], stiffnesses: [100, -5]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
