case: c.yaml
records:
  - {record: a.txt, dt: 0.01, scal: 2}
