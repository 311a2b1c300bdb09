case: c.yaml
records: [{synthetic: {seed: 1}}]
baseline: b.yaml
