case: c.yaml
records: [{synthetic: {seed: 1}}
