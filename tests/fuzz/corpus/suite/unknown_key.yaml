case: c.yaml
records: [{synthetic: {seed: 1}}]
recrods: 1
