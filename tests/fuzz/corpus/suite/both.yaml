case: c.yaml
records:
  - {record: a.txt, synthetic: {seed: 1}}
