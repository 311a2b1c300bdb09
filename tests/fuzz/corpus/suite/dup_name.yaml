case: c.yaml
records:
  - {synthetic: {seed: 1}}
  - {synthetic: {seed: 1, pga: 100}}
